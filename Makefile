# delkit: `make demo` runs the main job, `make test` runs every test.
# Both install what they need themselves; nothing here relies on a hand-made setup.

CARGO ?= cargo
OUT ?= out

.PHONY: demo test fmt-check clippy doc rust-test

demo:
	mkdir -p $(OUT)
	$(CARGO) run --release -p pass-through --bin pass-through-demo -- --out $(OUT)

test: fmt-check clippy doc rust-test

fmt-check:
	$(CARGO) fmt --all --check

clippy:
	$(CARGO) clippy --workspace --all-targets -- -D warnings

doc:
	RUSTDOCFLAGS="-D warnings" $(CARGO) doc --workspace --no-deps

rust-test:
	$(CARGO) test --workspace
