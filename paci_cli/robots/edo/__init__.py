"""The Comau e.DO: URDF, description and the generator that writes them."""
