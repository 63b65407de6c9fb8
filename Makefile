# The two commands of the README: `make book` and `make test`. Both set up .venv first.
PYTHON ?= python3.11
VENV   := .venv
BIN    := $(VENV)/bin
STAMP  := $(VENV)/.installed

.PHONY: book test test-other-cpu rebuild clean bench fuzz strip notebook

$(STAMP): requirements.txt constraints.txt pyproject.toml
	@test -x $(BIN)/python || $(PYTHON) -m venv $(VENV) || python3 -m venv $(VENV)
	$(BIN)/python -m pip install -q --upgrade "pip>=24"
	$(BIN)/python -m pip install -q -r requirements.txt
	@touch $(STAMP)

## make book: build the HTML book from clean, every notebook executed (_build/html): the notebooks
## run in parallel into the build's execution cache first (book/_tools/preexecute.py), then the build
book: $(STAMP)
	rm -rf _build
	PATH="$(abspath $(BIN)):$$PATH" $(BIN)/python book/_tools/preexecute.py
	PATH="$(abspath $(BIN)):$$PATH" $(BIN)/jupyter-book build . -W --keep-going

## make rebuild: incremental rebuild (only changed pages are re-read; a notebook whose code changed is re-executed)
rebuild: $(STAMP)
	PATH="$(abspath $(BIN)):$$PATH" $(BIN)/jupyter-book build . -W --keep-going

## make test: unit, property and doctests, nbval over every notebook, then a clean -W build
test: $(STAMP)
	PATH="$(abspath $(BIN)):$$PATH" $(BIN)/python -m pytest -n 2 --dist loadfile --nbval \
		--nbval-sanitize-with book/nbval_sanitize.cfg -p no:cacheprovider --ignore=tests/browser
	$(MAKE) book
	PATH="$(abspath $(BIN)):$$PATH" $(BIN)/python -m pytest -p no:cacheprovider tests/browser

## make test-other-cpu: nbval over every notebook as on another CPU: OpenBLAS's SSE-only kernels (Nehalem),
## numpy's baseline SIMD, glibc's libm without FMA; a stored output printing a last-bit-sensitive number fails here.
## OTHER_CPU sets the emulation (e.g. OTHER_CPU="OPENBLAS_CORETYPE=Prescott"; AVX-512 libm rounding: "ARMTRAJ_ULP_NOISE=svml
## PYTHONPATH=$$PWD/.ci/other_cpu", see .ci/other_cpu/sitecustomize.py), OTHER_CPU_NB=book/X.ipynb one notebook.
OTHER_CPU ?= OPENBLAS_CORETYPE=Nehalem NPY_DISABLE_CPU_FEATURES=X86_V3 GLIBC_TUNABLES=glibc.cpu.hwcaps=-FMA,-AVX2
OTHER_CPU_NB ?= book
test-other-cpu: $(STAMP)
	env $(OTHER_CPU) PATH="$(abspath $(BIN)):$$PATH" $(BIN)/python -m pytest -n 2 --dist loadfile --nbval \
		--nbval-sanitize-with book/nbval_sanitize.cfg -p no:cacheprovider $(OTHER_CPU_NB)

## make bench: the benchmark (installs requirements-bench.txt); writes benchmarks/results.md and .json.
## BENCH_ARGS="--book" also times a clean book build; "--sizes 1e3,1e5" other sample counts.
bench: $(STAMP)
	$(BIN)/python -m pip install -q -r requirements-bench.txt
	PATH="$(abspath $(BIN)):$$PATH" $(BIN)/python benchmarks/bench.py $(BENCH_ARGS)

## make fuzz: random problems drawn as Ruckig's tests draw them, every motion checked (end state, limits between
## samples, continuity) and compared with Ruckig (every S-curve) and toppra (every time-optimal problem): 1e5 per
## generator and kind, 1e4 time-optimal, 1e4 per blend kind (blend_through circular and smooth: every path's ends and
## deviation at every waypoint checked, every path timed by time_optimal on a uniform grid of U{60..250} points and
## 1 % / 2 % of them at the automatic grid too, limits checked between samples; 2e4 of the change-of-units and of the
## phase- and un-synchronised S-curve kinds)
## (FUZZ_N sets the count per kind, FUZZ_FRACTION scales every kind's default, FUZZ_SEED the seed, FUZZ_ARGS passes
## more, e.g. --kinds, --jobs), on every CPU; failing inputs go to tests/fuzz/failures.json, which make test replays.
## Its cost, measured without running it all: every kind prints its CPU seconds and their estimate at the default
## count ("at n"). A sample of 1-2 % is enough for every kind but the blends, whose automatic-grid share is
## heavy-tailed (0.01-23 s a problem): measure those apart with a larger share of it, weighed back by the estimate
## (its standard error printed), e.g.
##   make fuzz FUZZ_FRACTION=0.02 FUZZ_ARGS="--jobs 1 --kinds scurve,cubic,quintic,lspb,trapezoid,polynomial,spline,lspb_via,time_optimal"
##   make fuzz FUZZ_FRACTION=0.1 FUZZ_ARGS="--jobs 1 --kinds blend_through --share-scale 5"
FUZZ_N ?=
FUZZ_FRACTION ?=
FUZZ_SEED ?= 0
fuzz: $(STAMP)
	PATH="$(abspath $(BIN)):$$PATH" $(BIN)/python tests/fuzz/harness.py --seed $(FUZZ_SEED) $(if $(FUZZ_N),--n $(FUZZ_N)) $(if $(FUZZ_FRACTION),--fraction $(FUZZ_FRACTION)) $(FUZZ_ARGS)

## make notebook NB=book/X.ipynb: re-execute one chapter in place, then keep only its text outputs
notebook: $(STAMP)
	PATH="$(abspath $(BIN)):$$PATH" $(BIN)/jupyter execute --inplace $(NB)
	$(BIN)/python book/_tools/strip_outputs.py --collapse-setup $(NB)

## make strip: keep only the text outputs nbval compares in every stored notebook (figures are rebuilt by the build)
strip: $(STAMP)
	$(BIN)/python book/_tools/strip_outputs.py --collapse-setup book/*.ipynb

clean:
	rm -rf _build
