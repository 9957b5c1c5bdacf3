# The paper's studies (Section V-B) with the tec tools, one tool invocation per run.
#
#   make -C share/tec/experiments quick         a reduced grid of every study (minutes; CI)
#   make -C share/tec/experiments full -j2      the paper's grid (hours; see docs/reproduction.md)
#   make -C share/tec/experiments tiny          12 coverage runs (the Slurm test's grid)
#   make ... GRID=full timing                   one study: prep timing coverage closed compare figures
#   make ... GRID=full compare-figures          the controller comparison (docs/comparison.md) alone
#   make ... GRID=full robust robust-figures    the robustness corpus (issue 18; docs/comparison.md)
#   make ... GRID=full table                    print the runs as TSV (what share/tec/slurm runs)
#
# Variables: OUT (default results/GRID here), BIN (the tools' folder, with or without a
# trailing slash; default the build tree's, else the PATH's), DATA (the authors' clouds;
# default ../shared/data beside the checkout, left out with a warning when absent; given, it
# must hold cup_X.ply and plate_shapes.ply), THREADS per run (default 1: make -j runs N at once). The runs are defined once,
# in runs.sh; only missing outputs are recomputed, and every tool writes atomically, so an
# interrupted sweep resumes where it stopped. $(OUT)/index.json lists every run.
SHELL := /bin/sh
.DELETE_ON_ERROR:
.SUFFIXES:
MAKEFLAGS += --no-builtin-rules

HERE := $(patsubst %/,%,$(dir $(abspath $(lastword $(MAKEFILE_LIST)))))
ROOT := $(abspath $(HERE)/../../..)
GRID ?= quick
OUT ?= $(HERE)/results/$(GRID)
# make splits target names at spaces and the recipes quote with ': such a folder would make
# stray folders and failing runs, so it is refused before anything runs.
ifneq ($(words $(OUT))$(findstring ',$(OUT))$(findstring ",$(OUT))$(findstring \,$(OUT)),1)
$(error OUT='$(OUT)': a results folder whose path holds spaces, quotes or backslashes cannot be used by make; choose another)
endif
override OUT := $(abspath $(OUT))
BIN ?= $(if $(wildcard $(ROOT)/build/tools/tec-cover),$(ROOT)/build/tools/,)
# The tools' folder with or without its trailing slash.
override BIN := $(if $(strip $(BIN)),$(patsubst %//,%/,$(strip $(BIN))/),)
DATA ?= $(abspath $(ROOT)/../shared/data)
# DATA given (command line or environment, not empty) must hold the authors' captures: runs.sh stops
# otherwise; the default may be absent (a clone without ../shared), and then it says so.
DATA_REQUIRED := $(if $(and $(strip $(DATA)),$(filter command line environment environment override,$(origin DATA))),yes,no)
THREADS ?= 1

GRIDS := tiny quick full
.PHONY: all help table clean prep timing coverage closed compare compare-figures robust robust-figures figures $(GRIDS)
all: figures

# `make quick` and friends: the whole sweep of that grid in a make of its own.
$(GRIDS):
	@$(MAKE) --no-print-directory -f $(HERE)/Makefile GRID=$@ all

help:
	@sed -n '2,15p' $(HERE)/Makefile

# The rules, generated from runs.sh when the makefile is read (unless only a grid's name or
# help was asked for: that make generates its own). runs.tsv changes only when a definition
# does; the figures depend on it, so a changed figure command redraws them (runs are not
# redone: delete a run's output to redo it).
ifneq ($(filter-out $(GRIDS) help,$(or $(MAKECMDGOALS),all)),)
generated := $(shell mkdir -p '$(OUT)' && GRID='$(GRID)' OUT='$(OUT)' BIN='$(BIN)' DATA='$(DATA)' DATA_REQUIRED='$(DATA_REQUIRED)' THREADS='$(THREADS)' \
  sh '$(HERE)/runs.sh' > '$(OUT)/runs.tsv.tmp' && awk -v table='$(OUT)/runs.tsv' -f '$(HERE)/rules.awk' '$(OUT)/runs.tsv.tmp' > '$(OUT)/runs.mk.tmp' && \
  { cmp -s '$(OUT)/runs.tsv.tmp' '$(OUT)/runs.tsv' && rm -f '$(OUT)/runs.tsv.tmp' || mv '$(OUT)/runs.tsv.tmp' '$(OUT)/runs.tsv'; } && \
  mv '$(OUT)/runs.mk.tmp' '$(OUT)/runs.mk' && echo ok)
ifneq ($(generated),ok)
$(error cannot generate the runs of GRID=$(GRID) into $(OUT))
endif
include $(OUT)/runs.mk
endif

prep: $(STUDY_prep)
timing: $(STUDY_timing)
coverage: $(STUDY_coverage)
closed: $(STUDY_closed)
compare: $(STUDY_compare)
robust: $(STUDY_robust)
figures: $(STUDY_figures)
# The comparison's figures and table alone (they need only the compare runs).
compare-figures: $(filter $(OUT)/figures/compare%,$(STUDY_figures))
# The robustness study's figures and tables alone (docs/comparison.md).
robust-figures: $(filter $(OUT)/figures/robust%,$(STUDY_figures))

table:
	@cat '$(OUT)/runs.tsv'

clean:
	rm -rf '$(OUT)'
