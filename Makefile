# Re-issue of JPL memo EM-3455-00-005 as an executable Jupyter Book.
#
#   make          HTML site + PDF (bootstraps .venv/ and, as root, the TeX packages)
#   make test     the whole test suite, including a build of the real book
#   make check    the fast lane: data check + nav tests, no book build
#   make help     every target
#
# Every step prints what it is doing ("==> ..."). Nothing is rebuilt unless a
# source changed: a second `make` returns at once without starting Sphinx.

SHELL := /bin/bash
.SHELLFLAGS := -eu -o pipefail -c
.DEFAULT_GOAL := all
MAKEFLAGS += --no-builtin-rules --no-print-directory
.DELETE_ON_ERROR:

# The interpreter: whatever python3 is first on PATH, or PYTHON=/path/to/python3.X.
# Supported: PY_MIN to PY_MAX (requires-python in pyproject.toml, one uv.lock).
PYTHON_GIVEN := $(filter command line environment override,$(origin PYTHON))
PYTHON     ?= python3
PY_MIN     := 3.11
PY_MAX     := 3.13
UV_VERSION := 0.13.15
# "X.Y" of $(PYTHON), "unsupported X.Y" outside PY_MIN..PY_MAX, empty if there is
# none (any Python can run it: no f-strings, no print function).
PY_PROBE    = $(shell $(PYTHON) -c 'import sys; v = tuple(sys.version_info[:2]); r = lambda s: tuple(map(int, s.split("."))); sys.stdout.write("%s%d.%d" % ("" if r("$(PY_MIN)") <= v <= r("$(PY_MAX)") else "unsupported ", v[0], v[1]))' 2>/dev/null)
PY_HINT    := this project needs Python $(PY_MIN) to $(PY_MAX): install one and run make PYTHON=/path/to/python3.X
# The locked environment: .venv/, made from the first interpreter used here.
# `make PYTHON=...` with another Python X.Y uses .venv-X.Y/ beside it, so one
# interpreter's environment never replaces the other's. VENV=dir overrides.
# The interpreter is asked only when it was named or an environment is to be
# made (a no-op `make` starts no Python); outside the range make stops at once.
ifneq ($(filter-out clean distclean help,$(or $(MAKECMDGOALS),all)),)
ifneq ($(PYTHON_GIVEN)$(if $(wildcard $(or $(VENV),.venv)/.locked),,none),)
PYTHON_XY  := $(PY_PROBE)
ifeq ($(PYTHON_XY),)
$(error no $(PYTHON) found; $(PY_HINT))
endif
ifneq ($(filter unsupported,$(PYTHON_XY)),)
$(error $(PYTHON) is Python $(lastword $(PYTHON_XY)); $(PY_HINT))
endif
endif
endif
ifeq ($(origin VENV),undefined)
VENV       := .venv
VENV_XY    := $(if $(PYTHON_XY),$(shell sed -n 's/^version\(_info\)\{0,1\} *= *\([0-9]*\.[0-9]*\).*/\2/p' .venv/pyvenv.cfg 2>/dev/null))
ifneq ($(VENV_XY),)
ifneq ($(PYTHON_XY),$(VENV_XY))
VENV       := .venv-$(PYTHON_XY)
endif
endif
endif
PY         := $(VENV)/bin/python
UV         := .tools/bin/uv
ENV_STAMP  := $(VENV)/.locked

STAGE      := _build/stage
STAGE_OUT  := $(STAGE)/_build
STAMPS     := _build/.stamps
HTML_DIR   := _build/html
PDF_NAME   := em-3455-00-005.pdf
PDF_FILE   := _build/pdf/$(PDF_NAME)

# The sources (mk/sources.mk: the one definition, also the digests'):
# SOURCES, and SOURCES.nav, SOURCES.data of the data check.
include mk/sources.mk
# The outputs are stamped with the git commit of their sources: a new commit
# (or a change of the modified state) rebuilds them, even with the same sources.
GIT_STATE := $(shell git rev-parse --short=12 HEAD 2>/dev/null)$(shell git status --porcelain --untracked-files=no 2>/dev/null | grep -q . && echo +modified)
COMMIT_STAMP := $(STAMPS)/commit
$(shell mkdir -p $(STAMPS); [ -f $(COMMIT_STAMP) ] && [ "$$(cat $(COMMIT_STAMP))" = "$(GIT_STATE)" ] || echo "$(GIT_STATE)" > $(COMMIT_STAMP))
INPUTS   := $(SOURCES) $(ENV_STAMP) $(COMMIT_STAMP)

# The chapters import `nav` from the repository root.
export PYTHONPATH := $(CURDIR)
export MPLBACKEND := Agg
export PYDEVD_DISABLE_FILE_VALIDATION := 1
# One BLAS thread per process: two chapter kernels run side by side on two
# cores, and OpenBLAS's own threads on top of them (small matrices, many
# calls) made the chapters twice as slow (ch5 14 s -> 8 s with two kernels at
# once). Set them in the environment to choose otherwise.
export OPENBLAS_NUM_THREADS ?= 1
export OMP_NUM_THREADS ?= 1
export MKL_NUM_THREADS ?= 1

JB       := $(PY) book/_ext/compat.py build book --config $(CURDIR)/_config.yml --toc $(CURDIR)/_toc.yml
JB_FLAGS := -n -W --keep-going
# Show what the build does (chapters executed, warnings, errors) and keep the
# full log in $(STAGE)/*.log; paths relative to the repository. Sphinx's own
# "build succeeded" is not shown: each builder prints one, and the result is
# the published site, so `make` says "build succeeded" once, after publishing
# (BUILT). awk exits 0, so with pipefail the recipe fails exactly when
# jupyter-book does.
LOG_FILTER := awk -v root='$(CURDIR)/' 'function rel(s,  i) { while ((i = index(s, root)) > 0) s = substr(s, 1, i - 1) substr(s, i + length(root)); return s } { gsub(/\033\[[0-9;]*m/, ""); $$0 = rel($$0) } /NbParserConfig|MdParserConfig|IPKernelApp/ { next } /An error occurred while executing the following cell/ { show = 60 } show > 0 { show--; print "    " $$0; fflush(); next } /Executing|Executed|WARNING|ERROR|Error|Traceback|Exception|build finished|Output written|^!|^l\.[0-9]/ { print "    " $$0; fflush() }'
# The publishing recipes leave $(BUILT); the goal that started them says
# "build succeeded" once (a no-op make prints nothing).
BUILT    := $(STAMPS)/.built
SUCCEEDED = @[ ! -f $(BUILT) ] || { rm -f $(BUILT); echo "==> build succeeded"; }

APT_PACKAGES := $(shell grep -v '^\s*\#' apt.txt)
# The report needs TeX; the tests also need poppler and Chromium. Either set
# missing installs the whole of apt.txt.
BUILD_CMDS   := xelatex latexmk
# Any one of a,b will do; CHROMIUM=/path/to/chrome names the browser of the tests.
BROWSERS     := chromium,chromium-browser,google-chrome-stable,google-chrome
TEST_CMDS    := $(BUILD_CMDS) pdftoppm $(or $(CHROMIUM),$(BROWSERS))
SYSTEM_CMDS  ?= $(TEST_CMDS)
# Without apt-get, system-deps prints the equivalent command (mk/port.mk) of
# the first of dnf, pacman, brew found (else tlmgr); PKG_MANAGER= overrides.
PKG_MANAGER  ?=

.PHONY: all html pdf preview test check bench check-cold check-repro clean distclean help env system-deps build-deps

# One build at a time per checkout: two builds sharing _build/stage would
# corrupt each other. buildlock.py holds the lock, runs the build in its own
# process group and passes SIGINT/SIGTERM on to all of it.
# (stdlib only: the bare python3 before .venv exists, .venv's after: faster)
LOCKED := mkdir -p _build && exec $(if $(wildcard $(PY)),$(PY),$(PYTHON)) -I -S book/_ext/buildlock.py _build/.lock $(MAKE) -s

all: ## build the HTML site and the PDF (default)
	@rm -f $(BUILT); $(LOCKED) -j2 $(STAMPS)/html $(PDF_FILE)
	$(SUCCEEDED)
	@echo "HTML: $(HTML_DIR)/index.html"
	@echo "PDF:  $(PDF_FILE)"

html: ## build the HTML site into _build/html
	@rm -f $(BUILT); $(LOCKED) $(STAMPS)/html
	$(SUCCEEDED)

pdf: ## build the PDF into _build/pdf
	@rm -f $(BUILT); $(LOCKED) $(PDF_FILE)
	$(SUCCEEDED)

# The writing loop: book/_ext/preview.py serves _build/html on localhost,
# runs `make html` (this pipeline, atomic publish) when a source is saved and
# reloads the open page. PREVIEW_PORT=0 picks a free port.
PREVIEW_PORT ?= 8000
preview: $(ENV_STAMP) ## serve the site on http://127.0.0.1:PREVIEW_PORT/ (8000), rebuild on save, reload the page; Ctrl-C stops
	@$(PY) book/_ext/preview.py $(CURDIR) --port $(PREVIEW_PORT)

help: ## list the targets
	@grep -hE '^[a-z-]+:.*## ' $(MAKEFILE_LIST) | sed -E 's/:.*## /\t/' | expand -t 14

env: $(ENV_STAMP) ## create the locked Python environment (.venv/; PYTHON=... for another interpreter)

# --- environment -----------------------------------------------------------
$(UV):
	@echo "==> bootstrapping uv $(UV_VERSION) into .tools/ from $$($(PYTHON) --version)"
	@$(PYTHON) -m venv .tools || { rm -rf .tools; echo "error: $(PYTHON) cannot create a virtual environment (on Debian or Ubuntu: sudo apt-get install python3-venv)" >&2; exit 1; }
	.tools/bin/python -m pip install --quiet --disable-pip-version-check uv==$(UV_VERSION)

$(ENV_STAMP): export UV_PROJECT_ENVIRONMENT := $(VENV)
$(ENV_STAMP): pyproject.toml uv.lock | $(UV)
	@echo "==> installing the locked Python environment into $(VENV)/ (uv sync --locked)"
	UV_PYTHON_DOWNLOADS=never $(UV) sync --locked --compile-bytecode --python $(PYTHON) --quiet
	@touch $@

build-deps:
	@$(MAKE) system-deps SYSTEM_CMDS="$(BUILD_CMDS)"

system-deps: ## install the Debian packages of apt.txt if a tool is missing
	@missing=""; for c in $(SYSTEM_CMDS); do found=""; for a in $${c//,/ }; do command -v "$$a" >/dev/null 2>&1 && found=1; done; [ -n "$$found" ] || missing="$$missing $${c%%,*}"; done; \
	if [ -n "$$missing" ]; then \
	  pm="$(PKG_MANAGER)"; for m in apt-get dnf pacman brew tlmgr; do [ -n "$$pm" ] || ! command -v $$m >/dev/null 2>&1 || pm=$$m; done; \
	  if [ "$${pm:=tlmgr}" != apt-get ]; then \
	    $(MAKE) -s system-hint PKG_MANAGER="$$pm" MISSING="$${missing# }"; exit 1; \
	  fi; \
	  if [ "$$(id -u)" != 0 ]; then \
	    echo "error: missing$$missing; install them with: sudo apt-get update && sudo apt-get install -y --no-install-recommends $(APT_PACKAGES)" >&2; exit 1; \
	  fi; \
	  echo "==> missing$$missing: installing the Debian packages of apt.txt (TeX Live, Chromium; takes several minutes)"; \
	  apt-get update -qq; \
	  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends $(APT_PACKAGES) >/dev/null; \
	  echo "==> system packages installed"; \
	fi

# --- the book ----------------------------------------------------------------
# 1. data check (python -m nav check), once per build, only when nav/ or data/
#    changed;
# 2. preexec.py executes the chapters missing from the execution cache, in
#    parallel worker processes, and is the cache's only writer; it drops the
#    cached chapters whose recorded modules or data files changed;
# 3. the HTML and the LaTeX/PDF builders run side by side (separate Sphinx
#    output trees) and only read the cache (book/_ext/cache_only.py); with
#    both goals the site is published after the PDF (mk/review.mk);
# 4. publish.py checks that no source changed while they ran, then moves the
#    result into place (signals held during the swap), so an interrupted or
#    failed build leaves the last good site and PDF intact.
STAGE_PDF := $(STAGE)/pdf
LATEX_OUT := $(STAGE_PDF)/_build/latex
PUBLISH   := $(PY) book/_ext/publish.py --verify $(CURDIR)
# a site deleted by hand is built again
$(shell [ -f $(HTML_DIR)/index.html ] || rm -f $(STAMPS)/html)
.PRECIOUS: $(PDF_FILE)

$(STAMPS)/data: $(SOURCES.nav) $(SOURCES.data) $(ENV_STAMP) | build-deps
	@echo "==> checking data/ (python -m nav check)"
	@$(PY) -m nav check --data data
	@touch $@

$(STAMPS)/executed: $(INPUTS) $(STAMPS)/data
	@mkdir -p $(STAGE)
	@$(PY) book/_ext/preexec.py $(CURDIR) 2>&1 | { grep --line-buffered -v -E 'IPKernelApp|NbParserConfig' || [ $$? = 1 ]; }
	@touch $@

# The results of `python -m nav report --json`, for the results record (book/_ext/record.py).
NAV_REPORT := $(STAGE_OUT)/nav-report.json
$(NAV_REPORT): $(SOURCES.nav) $(SOURCES.data) $(ENV_STAMP) $(STAMPS)/data
	@mkdir -p $(@D)
	@$(PY) -m nav report --json --data $(or $(NAV_DATA_DIR),data) > $@.tmp && mv $@.tmp $@

# The HTML build writes into $(STAGE) and its stamp says how the stage links
# the PDF (mk/review.mk): "pending" (this make run builds the PDF beside it:
# publish.py copies it into the site and checks its digest), "linked" (a PDF
# of these sources was copied in by the build) or "none".
$(STAMPS)/html-stage: $(STAMPS)/executed $(NAV_REPORT)
	@echo "==> building HTML (outputs from the execution cache; errors and warnings fail the build)"
	@$(HTML_ENV) $(JB) --path-output $(STAGE) $(JB_FLAGS) --builder html 2>&1 | tee $(STAGE)/html.log | $(LOG_FILTER)
	@if [ -n "$(HTML_ENV)" ]; then echo pending; elif [ -f $(STAGE_OUT)/html/$(PDF_NAME) ]; then echo linked; else echo none; fi > $@

$(STAMPS)/html: $(STAMPS)/html-stage
	@echo "==> publishing $(HTML_DIR)"
	@mode=$$(cat $<); $(PUBLISH) $(if $(HTML_ENV),$$( [ "$$mode" = none ] || echo --pdf $(PDF_FILE)),$$( [ "$$mode" != pending ] || echo --pdf $(PDF_FILE))) $(STAGE_OUT)/html $(HTML_DIR)
	@touch $@ $(BUILT)

$(PDF_FILE): $(STAMPS)/executed
	@echo "==> building PDF (LaTeX via xelatex)"
	@$(JB) --path-output $(STAGE_PDF) $(JB_FLAGS) --builder pdflatex 2>&1 | tee $(STAGE)/pdf.log | $(LOG_FILTER)
	@echo "==> publishing $(PDF_FILE)"
	@$(PUBLISH) $(LATEX_OUT)/$(PDF_NAME) $@
	@touch $(BUILT)

# --- checks ------------------------------------------------------------------
test: $(ENV_STAMP) | system-deps ## run all tests (builds the real book first)
	@$(MAKE) all
	@echo "==> running the test suite ($(TEST_JOBS) workers, one test file per worker)"
	$(PY) -m pytest $(PYTEST_PARALLEL)

# The fast lane: the data check and the nav unit, oracle and property tests
# (tests/test_nav_*, test_phys*, the memo-fidelity, analysis, property and
# layout files) without those marked heavy; no book build, no TeX.
CHECK_TESTS := $(wildcard tests/test_nav_*.py tests/test_phys*.py tests/test_fidelity_*.py) \
               tests/test_analysis.py tests/test_properties.py tests/test_whatif_memo_invariance.py \
               tests/test_layout.py tests/test_compat.py tests/test_sources.py
check: $(ENV_STAMP) ## the fast lane: data check + nav unit, oracle and property tests (not the heavy ones), no book build
	@echo "==> checking data/ (python -m nav check)"
	@$(PY) -m nav check --data data
	@echo "==> nav unit, oracle and property tests (not heavy; make test runs them all)"
	@$(PY) -m pytest -q -m 'not heavy and not slow' $(PYTEST_PARALLEL) $(CHECK_TESTS)

# The test files run side by side (pytest-xdist), a file per worker so that its
# module fixtures (a scratch build) are made once; TEST_JOBS=1 runs them in turn.
# In the order of tests/conftest.py (the builds first): xdist would otherwise
# hand out the files with the most tests first.
TEST_JOBS ?= auto
PYTEST_PARALLEL = $(if $(filter 1,$(TEST_JOBS)),,-n $(TEST_JOBS) --dist loadfile --no-loadscope-reorder)
export PYTEST_PARALLEL

bench: $(ENV_STAMP) | system-deps ## benchmark the build and the nav kernels
	$(PY) bench/bench_build.py --json _build/bench.json

RUNS ?= 5
check-cold: $(ENV_STAMP) | system-deps ## RUNS cold builds in a scratch copy: each chapter executed once, before Sphinx
	$(PY) bench/bench_build.py --runs $(RUNS) --no-tests --no-nav --json _build/check-cold.json

check-repro: $(ENV_STAMP) | system-deps ## two clean builds of this commit must agree
	$(PY) bench/check_repro.py

clean: ## remove build outputs and caches (never sources, data or .venv)
	rm -rf _build .pytest_cache .hypothesis
	find . -path './.venv*' -prune -o -path ./.tools -prune -o -type d -name __pycache__ -print | xargs rm -rf

distclean: clean ## also remove .venv/, .venv-X.Y/ and .tools/
	rm -rf .venv .venv-[0-9]* .tools

# other interpreters and systems; review (#13): results record, make diff, make release
include mk/port.mk mk/review.mk
