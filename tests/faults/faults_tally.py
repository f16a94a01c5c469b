"""What the fault suite counted (one worker's share under xdist: run it with -n 0 for the whole tally).

`make test` runs a short share of the suite; MILL_FAULTS_FULL=1 runs every case (about 4 minutes).
"""

import os

FULL = os.environ.get("MILL_FAULTS_FULL") == "1"

TALLY = {"runs": 0, "kills": 0, "faults_latched": 0, "setpoints_lost": 0, "files_lost": 0,
         "frames_replayed": 0, "frames_dropped": 0, "frames_delayed": 0, "frames_duplicated": 0,
         "stale_discarded": 0, "disk_full_saves": 0}
