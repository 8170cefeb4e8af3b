"""What a run leaves behind: the typed run summary and events, and the one reader of run folders.

Below the online loop (which writes them) and above the plan (which they refer to), so that the
loop, reports, sweeps and the e.DO link all read runs the same way.
"""
