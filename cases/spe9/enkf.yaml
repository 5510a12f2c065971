# SPE9 (three-phase black oil, 24 x 25 x 15, 26 wells; the deck of OPM opm-data, ODbL,
# see data/opm-data/NOTICE.md) with a synthetic truth, members on OPM Flow, SEQUENTIAL EnKF:
# two cycles of 3 report steps (30 days each); in the second cycle every member restarts
# from its own updated pressure, SWAT, SGAS and RS (a new deck whose SOLUTION holds them,
# its schedule starting at day 30) with its updated permeability multipliers. Parameters,
# truth and data as reduced.yaml (8 members, 6 report steps). See README.md.
forward: opm
seed: 9
deck: ../../data/opm-data/spe9/SPE9.DATA
parameters:
  layers: "1:3; 4:6; 7:9; 10:12; 13:15"
  ln_mean: 0
  ln_sd: 0.5
truth:
  seed: 909
  ln_multipliers: "0, 0, 0, 0, 0"
schedule:
  report_steps: 6
  forecast_steps: 0
ensemble:
  members: 8
update:
  method: enkf
  cycle_steps: 3
queue:
  kind: local
  width: 2
data:
  - {key: "WWIR:INJE1", sd: 10}
  - {key: "WBHP:PRODU2", sd: 10}
  - {key: "WOPR:PRODU2", sd: 15}
  - {key: "WBHP:PRODU3", sd: 10}
  - {key: "WOPR:PRODU3", sd: 15}
  - {key: "WBHP:PRODU4", sd: 10}
  - {key: "WOPR:PRODU4", sd: 15}
  - {key: "WBHP:PRODU5", sd: 10}
  - {key: "WOPR:PRODU5", sd: 15}
  - {key: "WBHP:PRODU6", sd: 10}
  - {key: "WOPR:PRODU6", sd: 15}
  - {key: "WBHP:PRODU7", sd: 10}
  - {key: "WOPR:PRODU7", sd: 15}
  - {key: "WBHP:PRODU8", sd: 10}
  - {key: "WOPR:PRODU8", sd: 15}
  - {key: "WBHP:PRODU9", sd: 10}
  - {key: "WOPR:PRODU9", sd: 15}
  - {key: "WBHP:PRODU10", sd: 10}
  - {key: "WOPR:PRODU10", sd: 15}
  - {key: "WBHP:PRODU11", sd: 10}
  - {key: "WOPR:PRODU11", sd: 15}
  - {key: "WBHP:PRODU12", sd: 10}
  - {key: "WOPR:PRODU12", sd: 15}
  - {key: "WBHP:PRODU13", sd: 10}
  - {key: "WOPR:PRODU13", sd: 15}
  - {key: "WBHP:PRODU14", sd: 10}
  - {key: "WOPR:PRODU14", sd: 15}
  - {key: "WBHP:PRODU15", sd: 10}
  - {key: "WOPR:PRODU15", sd: 15}
  - {key: "WBHP:PRODU16", sd: 10}
  - {key: "WOPR:PRODU16", sd: 15}
  - {key: "WBHP:PRODU17", sd: 10}
  - {key: "WOPR:PRODU17", sd: 15}
  - {key: "WBHP:PRODU18", sd: 10}
  - {key: "WOPR:PRODU18", sd: 15}
  - {key: "WBHP:PRODU19", sd: 10}
  - {key: "WOPR:PRODU19", sd: 15}
  - {key: "WBHP:PRODU20", sd: 10}
  - {key: "WOPR:PRODU20", sd: 15}
  - {key: "WBHP:PRODU21", sd: 10}
  - {key: "WOPR:PRODU21", sd: 15}
  - {key: "WBHP:PRODU22", sd: 10}
  - {key: "WOPR:PRODU22", sd: 15}
  - {key: "WBHP:PRODU23", sd: 10}
  - {key: "WOPR:PRODU23", sd: 15}
  - {key: "WBHP:PRODU24", sd: 10}
  - {key: "WOPR:PRODU24", sd: 15}
  - {key: "WBHP:PRODU25", sd: 10}
  - {key: "WOPR:PRODU25", sd: 15}
  - {key: "WBHP:PRODU26", sd: 10}
  - {key: "WOPR:PRODU26", sd: 15}
