# tacnav: the two commands of the README are `make demo` and `make test`;
# both set the project up first on a fresh machine.
VENV   := .venv
PY     := $(VENV)/bin/python
STAMP  := $(VENV)/.installed
SUDO   := $(shell [ "$$(id -u)" = 0 ] || echo sudo)
PLUNIT := $(wildcard tests/prolog/test_*.pl)

.PHONY: setup browser demo test pytest plunit bench clean

# `make setup` is everything `make test` needs, the browser included; `make demo`
# needs only the venv and SWI-Prolog, so it never installs chromium.
setup: $(STAMP) browser

browser:
	@command -v chromium >/dev/null 2>&1 || { \
	  echo "chromium not found: installing Debian's chromium (the browser tests of run.html drive it headless)"; \
	  $(SUDO) apt-get update -qq && $(SUDO) apt-get install -y -qq chromium; }

$(STAMP): pyproject.toml
	@command -v swipl >/dev/null 2>&1 || { \
	  echo "swipl not found: installing Debian's swi-prolog-nox"; \
	  $(SUDO) apt-get update -qq && $(SUDO) apt-get install -y -qq swi-prolog-nox; }
	@test -x $(PY) || python3 -m venv $(VENV)
	$(PY) -m pip install -q --upgrade pip
	$(PY) -m pip install -q -e '.[test]'
	@touch $(STAMP)

demo: $(STAMP)
	$(VENV)/bin/tacnav run scenarios/irst_printer.yaml

test: setup plunit pytest

plunit: setup
	@for f in $(PLUNIT); do \
	  echo "plunit $$f"; \
	  swipl -q -g 'run_tests' -t halt "$$f" || exit 1; \
	done

pytest: setup
	$(PY) -m pytest -q

bench: setup
	@for b in $(filter-out bench/experiments.py,$(wildcard bench/[a-z]*.py)); do echo "== $$b"; $(PY) $$b || exit 1; done

# the batches of docs/experiments.md, and its tables rewritten (a few minutes on 2 cores)
.PHONY: experiments
experiments: setup
	$(PY) bench/experiments.py

clean:
	rm -rf $(VENV) build *.egg-info runs
