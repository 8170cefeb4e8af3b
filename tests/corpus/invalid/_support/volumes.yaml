# placeholder occupancy volumes (their format is validated by the human_occupancy_volumes issue)
boxes: []
