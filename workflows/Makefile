# The quickstart pipeline of workflows/quickstart.yaml with the executables alone, for
# people who prefer Make (or a shell):
#   make -f workflows/Makefile                      # from the checkout's top folder
#   make -f workflows/Makefile OUT=/tmp/qs BUILD=/path/to/build
# Same stages and files as `workflow run workflows/quickstart.yaml`, folder for folder:
# OUT/frac (fracsim), OUT/map (mapper), OUT/darcy/case (OpenFOAM run of the mapped case),
# OUT/mask (the fractures on the EnKF's 20 x 20 grid), OUT/enkf (assim, with its figures),
# and the figures OUT/frac_figure, OUT/map_figure, OUT/darcy_figure.
# Make decides by modification times, so touching the scene reruns everything after it;
# the workflow runner decides by content hashes (docs/workflows.md).

ROOT  := $(abspath $(dir $(lastword $(MAKEFILE_LIST)))/..)
BUILD ?= $(ROOT)/build
OUT   ?= $(ROOT)/out/quickstart-make
override OUT := $(abspath $(OUT))

FRACSIM := $(BUILD)/fracsim/fracsim
MAPPER  := $(BUILD)/mapper/mapper
SOLVER  := $(BUILD)/flow/fracpipeDarcyFoam
ASSIM   := $(BUILD)/assim/assim
ASSIM_CASE := $(ROOT)/workflows/quickstart_assim.yaml
SCENE   := $(ROOT)/cases/quickstart.yaml
MAP     := $(ROOT)/cases/mapper/quickstart_map.yaml
export WM_PROJECT_DIR ?= /usr/share/openfoam

PYTHON  := /usr/bin/python3
FIGURES := $(OUT)/frac_figure/fractures.png $(OUT)/frac_figure/fields.png \
           $(OUT)/map_figure/grid.png $(OUT)/darcy_figure/production.png

.PHONY: all clean
all: $(OUT)/darcy/case/postProcessing/wells.csv $(OUT)/enkf/summary.json $(FIGURES)
	@echo "outputs: $(OUT)/frac $(OUT)/map $(OUT)/darcy $(OUT)/mask $(OUT)/enkf"
	@echo "figures: $(OUT)/frac_figure $(OUT)/map_figure $(OUT)/darcy_figure $(OUT)/enkf/figures"

# fracsim writes through DIR/.partial-<pid> and renames at the end: result.h5 only
# appears complete.
$(OUT)/frac/result.h5: $(SCENE) $(FRACSIM)
	$(FRACSIM) run $(SCENE) --out $(OUT)/frac --quiet

# The figures (matplotlib from Debian's python3): fracture pattern and wellbore pressure;
# pore pressure and mean stress, wellbore pressure with breakdown, bond-break events.
$(OUT)/frac_figure/fractures.png: $(OUT)/frac/result.h5 $(ROOT)/fracsim/plot_fracsim.py
	@mkdir -p $(OUT)/frac_figure
	$(PYTHON) $(ROOT)/fracsim/plot_fracsim.py $(OUT)/frac -o $@.tmp.png && mv $@.tmp.png $@

# fields.png stands for the three figures plot_fields.py writes (fields, wellbore, events).
$(OUT)/frac_figure/fields.png: $(OUT)/frac/result.h5 $(ROOT)/fracsim/plot_fields.py
	rm -rf $(OUT)/frac_figure.tmp && mkdir -p $(OUT)/frac_figure.tmp $(OUT)/frac_figure
	$(PYTHON) $(ROOT)/fracsim/plot_fields.py $(OUT)/frac -o $(OUT)/frac_figure.tmp
	mv $(OUT)/frac_figure.tmp/wellbore.png $(OUT)/frac_figure.tmp/events.png $(OUT)/frac_figure/
	mv $(OUT)/frac_figure.tmp/fields.png $@ && rmdir $(OUT)/frac_figure.tmp

$(OUT)/map_figure/grid.png: $(OUT)/map/grid.h5 $(ROOT)/mapper/plot_grid.py
	@mkdir -p $(OUT)/map_figure
	$(PYTHON) $(ROOT)/mapper/plot_grid.py $(OUT)/map -o $@.tmp.png && mv $@.tmp.png $@

$(OUT)/darcy_figure/production.png: $(OUT)/darcy/case/postProcessing/wells.csv \
                                    $(ROOT)/workflows/plot_production.py
	@mkdir -p $(OUT)/darcy_figure
	$(PYTHON) $(ROOT)/workflows/plot_production.py $(OUT)/darcy/case -o $@.tmp.png && mv $@.tmp.png $@

# The map file points at ../../out/quickstart/result.h5; point it at our fractures
# (the mapper reads `fractures.file` relative to the map file, so an absolute path here).
$(OUT)/map.yaml: $(MAP)
	@mkdir -p $(OUT)
	sed 's|^\(  file:\).*|\1 $(OUT)/frac/result.h5|' $(MAP) > $@.tmp && mv $@.tmp $@

$(OUT)/map/grid.h5: $(OUT)/map.yaml $(OUT)/frac/result.h5 $(MAPPER)
	$(MAPPER) run $(OUT)/map.yaml --out $(OUT)/map

# Run on a copy of the mapped case in a temporary folder, renamed when the solver succeeded.
$(OUT)/darcy/case/postProcessing/wells.csv: $(OUT)/map/grid.h5 $(SOLVER)
	rm -rf $(OUT)/darcy.tmp && mkdir -p $(OUT)/darcy.tmp
	cp -r $(OUT)/map/openfoam $(OUT)/darcy.tmp/case
	$(SOLVER) -case $(OUT)/darcy.tmp/case > $(OUT)/darcy.tmp/log.fracpipeDarcyFoam 2>&1 || \
	  { tail -20 $(OUT)/darcy.tmp/log.fracpipeDarcyFoam; rm -rf $(OUT)/darcy.tmp; exit 1; }
	rm -rf $(OUT)/darcy && mv $(OUT)/darcy.tmp $(OUT)/darcy

# The same fractures on the EnKF's one-layer 20 x 20 grid, no simulator decks.
$(OUT)/mask.yaml: $(MAP)
	@mkdir -p $(OUT)
	sed -e 's|^\(  file:\).*|\1 $(OUT)/frac/result.h5|' \
	    -e 's|^grid: .*|grid: {nx: 20, ny: 20, nz: 1, extent: [16 m, 16 m], dz: 1 m}|' \
	    -e 's|^output: .*|output: {openfoam: false, eclipse: false}|' $(MAP) > $@.tmp && mv $@.tmp $@

$(OUT)/mask/grid.h5: $(OUT)/mask.yaml $(OUT)/frac/result.h5 $(MAPPER)
	$(MAPPER) run $(OUT)/mask.yaml --out $(OUT)/mask

# The EnKF case with its first hypothesis' mask pointed at that grid.
$(OUT)/enkf.yaml: $(ASSIM_CASE)
	@mkdir -p $(OUT)
	sed 's|mask: set-by-the-workflow.h5|mask: $(OUT)/mask/grid.h5|' $(ASSIM_CASE) > $@.tmp && mv $@.tmp $@

$(OUT)/enkf/summary.json: $(OUT)/enkf.yaml $(OUT)/mask/grid.h5 $(ASSIM)
	$(ASSIM) run $(OUT)/enkf.yaml --out $(OUT)/enkf --quiet

clean:
	rm -rf $(OUT)
