# features/: streaming detectors built on engine/ (firmware rules apply).
# Nothing here yet; the detectors of later issues land in this folder.
