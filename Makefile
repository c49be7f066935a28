# exploreai: `make demo` runs the main job on the embedded world, `make test` runs the suite.
# Both set up what they need. The heavy dependencies (~8 GB, torch included) live in a shared
# environment keyed by the hash of requirements.lock and the Python version, so a fresh clone
# on a machine that already built it reuses it; each clone gets a thin .venv on top of it.
SHELL := /bin/bash
PYTHON ?= python3
CACHE ?= $(HOME)/.cache/exploreai
PYVER := $(shell $(PYTHON) -c 'import sys; print("%d.%d" % sys.version_info[:2])')
KEY := $(shell sha256sum requirements.lock | cut -c1-12)-py$(PYVER)
DEPS := $(CACHE)/deps-$(KEY)
VENV := .venv
PY := $(VENV)/bin/python
SITE = lib/python$(PYVER)/site-packages
OUT ?= out

.PHONY: setup demo test bench lab notebooks clean

setup: $(VENV)/.ready-$(KEY)

# No prerequisites on purpose: a fresh clone has a new requirements.lock mtime, the key is its hash.
$(DEPS)/.complete:
	rm -rf "$(DEPS)"
	$(PYTHON) -m venv "$(DEPS)"
	"$(DEPS)/bin/python" -m pip install -q --upgrade pip
	"$(DEPS)/bin/python" -m pip install -r requirements.lock
	touch "$@"

$(VENV)/.ready-$(KEY): $(DEPS)/.complete pyproject.toml
	rm -rf "$(VENV)"
	$(PYTHON) -m venv --without-pip "$(VENV)"
	echo "$(DEPS)/$(SITE)" > "$(VENV)/$(SITE)/_exploreai_deps.pth"
	"$(PY)" -m pip install -q --no-deps --no-build-isolation -e .
	touch "$@"

demo: setup
	"$(PY)" -m exploreai demo --out "$(OUT)/demo"

test: setup
	"$(PY)" -m pytest -q

bench: setup
	"$(PY)" benchmarks/render.py

# JupyterLab on the project's environment; the kernel is registered as "exploreai" (in .venv).
# LAB_ARGS adds options (e.g. LAB_ARGS="--no-browser --port 8899"); as root, --allow-root is added.
LAB_ARGS ?=
lab: setup
	"$(PY)" -m ipykernel install --sys-prefix --name exploreai --display-name "exploreai" >/dev/null
	PATH="$(CURDIR)/$(VENV)/bin:$(DEPS)/bin:$$PATH" "$(PY)" -m jupyterlab --ServerApp.root_dir="$(CURDIR)/notebooks" \
		$(if $(filter 0,$(shell id -u)),--allow-root) $(LAB_ARGS)

# re-run every notebook top to bottom and keep its outputs in the file (commit the result)
notebooks: setup
	PATH="$(CURDIR)/$(VENV)/bin:$(DEPS)/bin:$$PATH" "$(PY)" -m nbconvert --to notebook --execute --inplace \
		--ExecutePreprocessor.kernel_name=python3 --ExecutePreprocessor.timeout=900 notebooks/*.ipynb

clean:
	rm -rf "$(VENV)" "$(OUT)" .pytest_cache
