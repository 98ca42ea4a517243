# The shortened HSVA test 1010 case, shared by tools/main-job.sh, tools/sensitivity.sh and the
# slow validation test (sourced, not run): scenarios/hsva-1010.toml (the faithful sheet) on a 3 m x
# 2.5 m sheet (7,348 particles instead of 39,187) and for 8 s (1.6 m of cone travel) instead of
# 20 s. The cone is 0.61 m wide: the sheet leaves 0.95 m of ice either side of it, and 1.4 m
# (about four characteristic lengths) ahead of it at the end of the run.
hsva_short=(--set ice.length=3 --set ice.width=2.5)
hsva_short_duration=8
