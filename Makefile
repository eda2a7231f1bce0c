# ftjam: one-command set-up, test and book build.
PYTHON ?= python3
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed

.PHONY: venv test test-parts test-suite test-book test-rest test-rest-a test-rest-b test-notebooks test-portable check check-notebooks check-derivations lint format book browser-deps lab lab-setup lab-extensions book-nosolutions pdf clean

venv: $(STAMP)

# The package is byte-compiled once (the editable install does not, and where
# PYTHONDONTWRITEBYTECODE is set, as on many CI images, every process and kernel of the tests
# would compile it again; a module edited later is recompiled as usual).
$(STAMP): pyproject.toml constraints.txt
	$(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet -c constraints.txt -e ".[dev]"
	$(BIN)/python -m compileall -q ftjam scripts >/dev/null
	touch $(STAMP)

lint: venv
	$(BIN)/ruff check .
	$(BIN)/ruff format --check .

format: venv
	$(BIN)/ruff format .
	$(BIN)/ruff check --fix .

# Headless Chromium for the browser tests and poppler's pdftotext for reading the PDF's text
# (Debian's packages), installed when missing and this runs as root with apt-get (a CI machine);
# otherwise the browser tests skip and say why, and the PDF's text is read by pypdf (ten times
# slower).
BROWSER_PACKAGES = $$(command -v chromium >/dev/null 2>&1 || echo chromium) \
	$$(command -v pdftotext >/dev/null 2>&1 || echo poppler-utils)

browser-deps:
	@missing="$(BROWSER_PACKAGES)"; missing=$$(echo $$missing); if [ -n "$$missing" ]; then \
		if [ "$$(id -u)" = 0 ] && command -v apt-get >/dev/null 2>&1; then \
			export DEBIAN_FRONTEND=noninteractive; \
			apt-get update -qq && apt-get install -y -qq $$missing >/dev/null; \
		else echo "not found and not installable here: $$missing (the browser tests skip" \
			"without Chromium)"; fi; fi

# --all re-reads every page, so a warning in an unchanged page still fails the build; the
# execution cache is emptied first, so every chapter runs against the library as it is now
# (`make pdf` right after reuses these executions). MPLBACKEND does not matter: the book's
# extension removes it before any kernel starts.
book: venv
	rm -rf _build/.jupyter_cache
	$(BIN)/jupyter-book build . -W -n --keep-going --all

# The same book with every exercise solution left out, for handing out (into
# _build/nosolutions/_build/html; book/_ext/ftjam_sphinx.py reads FTJAM_HIDE_SOLUTIONS).
book-nosolutions: venv
	rm -rf _build/nosolutions/_build/.jupyter_cache
	FTJAM_HIDE_SOLUTIONS=1 $(BIN)/jupyter-book build . -W -n --keep-going --all \
		--path-output _build/nosolutions

# One PDF of the whole book (_build/pdf/ftjam-book.pdf), offline: the single-page HTML build,
# printed by headless Chromium once MathJax has typeset the math.
pdf: venv browser-deps
	$(BIN)/python scripts/build_pdf.py --output _build/pdf/ftjam-book.pdf

# `make test`: the venv (when missing), lint, then four parts at once, each part's output
# printed when it is done, and at the end the wall time of the whole command:
#   test-book       every notebook under nbval, then the tests of the book (pytest -m "book or
#                   notebook": the build with -W -n that executes every chapter, its animations
#                   drawn with 12 frames instead of the chapter's 36 (tests/conftest.py,
#                   FTJAM_BOOK_FRAMES), its pages, every page in headless Chromium, the PDF, and
#                   the exercise checks, whose answers the kernels of nbval and of the build
#                   recorded: no chapter or notebook is executed a second time for them);
#   test-rest-a     the rest of the suite (pytest -m "not book" on the test paths but
#   test-rest-b     notebooks/: unit, property, doctest, `python -m ftjam reproduce` and
#                   `verify-derivations`, the lab), in two halves of about the same cost: the
#                   package's doctests, the README and tests/test_[a-m]*.py, and
#                   tests/test_[n-z]*.py;
#   test-portable   the portable check (below).
# The book's part is the longest chain (about 400 CPU-seconds on a 2-core machine of CI's kind):
# it runs at normal priority, on a core of its own; the three others (about 250, 250 and 220)
# run under nice, share the other core, and both once the book's part is done. Each part is one
# sequential chain, and no chain is longer than half of the whole (about 1,150 CPU-seconds).
NICE := nice -n 10

test:
	@start=$$(date +%s); status=0; \
	$(MAKE) --no-print-directory test-parts || status=$$?; \
	verdict=passed; [ $$status -eq 0 ] || verdict=FAILED; \
	echo "make test: $$verdict in $$(( $$(date +%s) - start )) s of wall time"; \
	exit $$status

test-parts: venv lint browser-deps lab-setup
	@$(MAKE) --no-print-directory -j4 --output-sync=target test-book test-rest-a test-rest-b \
		test-portable

# The whole suite in one process (the parts of `make test` but the portable check).
test-suite: venv lab-setup
	$(BIN)/python -m pytest --durations=12

# The notebooks come first on the command line, so that nbval runs them before the book's tests
# read the answers their kernels recorded.
test-book: venv lab-setup
	$(BIN)/python -m pytest -m "book or notebook" --durations=12 notebooks tests

# The rest of the suite (pytest -m "not book"): the test paths of pyproject.toml (testpaths)
# but notebooks/, in two halves (REST_A and REST_B); `make test-rest` runs both and the
# notebooks (test-notebooks), the whole suite but the book's tests.
REST_A := ftjam README.md $(sort $(wildcard tests/test_[a-m]*.py))
REST_B := $(sort $(wildcard tests/test_[n-z]*.py))

test-rest: venv lab-setup
	@$(MAKE) --no-print-directory -j3 --output-sync=target test-rest-a test-rest-b test-notebooks

test-rest-a: venv lab-setup
	$(NICE) $(BIN)/python -m pytest -m "not book" -q --durations=12 $(REST_A)

test-rest-b: venv lab-setup
	$(NICE) $(BIN)/python -m pytest -m "not book" -q --durations=12 $(REST_B)

test-notebooks: venv lab-setup
	$(BIN)/python -m pytest -m "not book" notebooks --durations=12

# `make check`: the students' check of the derivations, in a few minutes: every notebook under
# nbval (their stored outputs equal a fresh execution) and `verify-derivations` (the paper's
# equations re-derived symbolically and checked numerically), at once; no book, PDF or lab.
check: venv
	@start=$$(date +%s); status=0; \
	$(MAKE) --no-print-directory -j2 --output-sync=target check-notebooks check-derivations \
		|| status=$$?; \
	verdict=passed; [ $$status -eq 0 ] || verdict=FAILED; \
	echo "make check: $$verdict in $$(( $$(date +%s) - start )) s of wall time"; \
	exit $$status

check-notebooks: venv
	$(BIN)/python -m pytest -q notebooks

check-derivations: venv
	$(BIN)/python -m ftjam verify-derivations

# The portable check: the results must not depend on the processor. Every notebook (nbval), the
# numeric unit tests with the doctests (test_verify.py runs `verify-derivations`) once more, in
# one numeric environment that differs from this machine's own in both ways a user's machine
# does: numpy without its top SIMD targets (the code path of an older or smaller processor) and
# one BLAS thread (another summation order), at the same time (scripts/numeric_variants.py's
# variant no-top-simd+one-thread; `--list` shows what a machine offers, and its blas-avx variant
# is for running by hand: CI must not set OPENBLAS_CORETYPE). This checks no less than running
# the two variants one after the other, as it did before: the two settings act on different
# code (NPY_DISABLE_CPU_FEATURES on numpy's own loops: sin, cos, sums; the BLAS threads on
# OpenBLAS's products and factorizations, whose kernels numpy's setting does not choose), so a
# result that changes with either one changes here too, unless the other change undid it to the
# last bit; and a result passes only if it is the same with both changed at once. It costs one
# run instead of two.
# MPLBACKEND=Agg on the way: the notebooks must not depend on it either. The property tests run
# the `portable` hypothesis profile (fewer examples: the same computations under another
# environment, the search itself is the `ci` profile's, in test-rest);
# FTJAM_HYPOTHESIS_PROFILE=dev make test-portable keeps dev.
PORTABLE_TESTS := ftjam notebooks tests/test_checks*.py tests/test_screws.py \
	tests/test_jacobians.py tests/test_failure*.py tests/test_combination*.py tests/test_cli_study.py \
	tests/test_equations.py tests/test_methods*.py tests/test_planar*.py tests/test_description.py \
	tests/test_kinematics*.py tests/test_model.py tests/test_study*.py tests/test_reproduction.py \
	tests/test_symbolic*.py tests/test_verify*.py tests/test_interactive.py tests/test_plotting_planar.py
PORTABLE_VARIANTS := no-top-simd+one-thread

test-portable: venv lab-setup
	MPLBACKEND=Agg FTJAM_HYPOTHESIS_PROFILE=$${FTJAM_HYPOTHESIS_PROFILE:-portable} \
		$(NICE) $(BIN)/python scripts/numeric_variants.py --only $(PORTABLE_VARIANTS) \
		-- $(BIN)/python -m pytest -q $(PORTABLE_TESTS)

# JupyterLab from the venv (the `lab` extra, part of `dev`). Its config, data and runtime dirs,
# IPython's profile and matplotlib's cache live in .venv, the kernel spec is the venv's python
# (--sys-prefix), no language server is searched for (the search runs npm): nothing is written to
# the home directory. Chapters of book/ open as notebooks (jupytext.toml, and jupytext as the
# default viewer of Markdown and MyST files). Extra options: make lab LAB_ARGS="--no-browser".
JUPYTER_ENV := JUPYTER_CONFIG_DIR="$(CURDIR)/$(VENV)/jupyter/config" \
	JUPYTER_DATA_DIR="$(CURDIR)/$(VENV)/jupyter/data" \
	JUPYTER_RUNTIME_DIR="$(CURDIR)/$(VENV)/jupyter/runtime" \
	IPYTHONDIR="$(CURDIR)/$(VENV)/ipython" \
	MPLCONFIGDIR="$(CURDIR)/$(VENV)/matplotlib"
LAB_STAMP := $(VENV)/.lab-ready
LAB_ARGS ?=

lab-setup: $(LAB_STAMP)

$(LAB_STAMP): $(STAMP)
	$(BIN)/python -m ipykernel install --sys-prefix --name python3 --display-name "Python 3" >/dev/null
	$(JUPYTER_ENV) $(BIN)/jupytext-config set-default-viewer markdown myst >/dev/null
	touch $@

lab: lab-setup
	$(JUPYTER_ENV) $(BIN)/jupyter lab --ServerApp.ip=127.0.0.1 --ServerApp.root_dir="$(CURDIR)" \
		--LanguageServerManager.autodetect=False $(LAB_ARGS)

# The lab's extensions as `make lab` sees them (the widget manager and jupytext must be enabled).
lab-extensions: lab-setup
	$(JUPYTER_ENV) $(BIN)/jupyter labextension list

clean:
	rm -rf _build $(VENV)
