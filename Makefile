# delkit: `make demo` runs the main job, `make test` runs every test.
# Both install what they need themselves; nothing here relies on a hand-made setup.

CARGO ?= cargo
OUT ?= out

.PHONY: demo test fmt-check clippy doc rust-test mission-test library-user python-build python-test

# The Python bindings are built and tested in a virtual environment of their own, created on
# first use from the package index (nothing installed by hand is assumed).
PYTHON ?= python3
VENV ?= .venv
PY_WHEELS ?= target/python-wheels

# The report's Tables 2 and 3 and Figure 1 (pass-through-demo), then the t2 world in MuJoCo
# driven by the Rust executor through the bindings, filmed headless (MUJOCO_GL: EGL, else
# OSMesa): out/t2/ gets summary.json, run.jsonl, the tables, the figures and
# pass_through_t2.mp4. The venv gets mujoco, imageio-ffmpeg (its own ffmpeg) and Pillow.
demo: python-build
	mkdir -p $(OUT)
	$(CARGO) run --release -p pass-through --bin pass-through-demo -- --out $(OUT)
	$(VENV)/bin/python -m delkit.mujoco.demo --open t2 --out $(OUT)/t2

test: fmt-check clippy doc rust-test mission-test library-user python-test

fmt-check:
	$(CARGO) fmt --all --check

clippy:
	$(CARGO) clippy --workspace --all-targets -- -D warnings

doc:
	RUSTDOCFLAGS="-D warnings" $(CARGO) doc --workspace --no-deps

rust-test:
	$(CARGO) test --workspace
	# The pass-through's simulated missions (issue 10's Must show 2 and 3): release mode, where
	# they take about half a minute instead of a quarter of an hour.
	$(CARGO) test --release -p pass-through --test survey --test slam_quality

# The mission end to end in the simulator (examples/pass-through/tests/mission.rs): it drives
# three robots with SLAM for minutes of simulated time, which takes seconds optimised and far
# longer unoptimised, so it runs in release (the debug run of rust-test skips it).
# MISSION_SEEDS=N runs seeds 0..N of each world (five by default: about 35 s on two cores).
MISSION_SEEDS ?= 5

mission-test:
	MISSION_SEEDS=$(MISSION_SEEDS) $(CARGO) test --release -p pass-through --test mission --test section11

# A crate outside the workspace that depends on del-plan with its default features off, as a
# library user would: it must build, load, plan and validate the pass-through mission, and its
# dependency tree must hold neither clap nor rayon (the command line's and the thread pool's).
LIBRARY_USER = examples/library-user/Cargo.toml

library-user:
	$(CARGO) run --locked --manifest-path $(LIBRARY_USER) --target-dir target/library-user
	@tree="$$($(CARGO) tree --locked --manifest-path $(LIBRARY_USER) --prefix none -e normal,build)" || exit 1; \
	if printf '%s\n' "$$tree" | grep -E '^(clap|rayon) '; then \
		echo "library-user: clap or rayon is in the tree of a crate with del-plan's default features off"; \
		exit 1; \
	fi; \
	echo "library-user: neither clap nor rayon in its dependency tree"

# The venv and the tools the Python tests need; redone when the requirements change.
$(VENV)/.delkit-requirements: bindings-python/requirements-test.txt
	test -x $(VENV)/bin/python || $(PYTHON) -m venv $(VENV)
	$(VENV)/bin/python -m pip install --quiet -r bindings-python/requirements-test.txt
	touch $@

# Builds the wheel (abi3, release) and installs it into the venv, so that the tests import
# what a user would install.
python-build: $(VENV)/.delkit-requirements
	rm -f $(PY_WHEELS)/delkit-*.whl
	$(VENV)/bin/maturin build --release --quiet -m bindings-python/Cargo.toml -o $(PY_WHEELS) \
		--interpreter $(VENV)/bin/python
	$(VENV)/bin/python -m pip install --quiet --force-reinstall --no-deps $(PY_WHEELS)/delkit-*.whl

python-test: python-build
	$(VENV)/bin/python -m pytest bindings-python/tests
