# PUNQ-S3 (19 x 28 x 5, three-phase, 6 producers; Floris et al. 2001, the case of seed
# chapter 7's later sections) with members on OPM Flow and ES-MDA from time zero. The deck
# is NOT shipped (it circulates without an open licence): put your copy as
# cases/punq/PUNQS3/PUNQS3.DATA (with the files it includes) or change `deck` below.
# Truth: your deck as it is (every multiplier 1); parameters: ln of a permeability
# multiplier of each of the five layers, prior N(0, 0.5^2). Data: BHP, GOR and water cut
# of the six producers at the first `schedule.report_steps` report steps of the deck's
# schedule (check that the deck's SUMMARY section asks for WBHP, WGOR and WWCT; adjust
# report_steps to your deck's schedule). See README.md.
forward: opm
seed: 3
deck: PUNQS3/PUNQS3.DATA
deck_help: "PUNQ-S3 is not shipped with fracpipe (no open licence); copy your own PUNQS3.DATA and the files it includes there, or point `deck` at it (cases/punq/README.md)"
parameters:
  layers: "1; 2; 3; 4; 5"
  ln_mean: 0
  ln_sd: 0.5
truth:
  seed: 303
  ln_multipliers: "0, 0, 0, 0, 0"
schedule:
  report_steps: 10
  forecast_steps: 0
ensemble:
  members: 40
update:
  esmda_alphas: "9.333333333333334, 7, 4, 2"
queue:
  kind: local
data:
  - {key: "WBHP:PRO-1", sd: 1}
  - {key: "WGOR:PRO-1", sd: 5}
  - {key: "WWCT:PRO-1", sd: 0.02}
  - {key: "WBHP:PRO-4", sd: 1}
  - {key: "WGOR:PRO-4", sd: 5}
  - {key: "WWCT:PRO-4", sd: 0.02}
  - {key: "WBHP:PRO-5", sd: 1}
  - {key: "WGOR:PRO-5", sd: 5}
  - {key: "WWCT:PRO-5", sd: 0.02}
  - {key: "WBHP:PRO-11", sd: 1}
  - {key: "WGOR:PRO-11", sd: 5}
  - {key: "WWCT:PRO-11", sd: 0.02}
  - {key: "WBHP:PRO-12", sd: 1}
  - {key: "WGOR:PRO-12", sd: 5}
  - {key: "WWCT:PRO-12", sd: 0.02}
  - {key: "WBHP:PRO-15", sd: 1}
  - {key: "WGOR:PRO-15", sd: 5}
  - {key: "WWCT:PRO-15", sd: 0.02}
