# planfig — the two commands most users need:
#   make figures   run the paper's experiments and write every figure, chart and the report to out/
#   make test      formatting, lints and the full test suite
CARGO ?= cargo
SCENES ?= scenes
OUT ?= out

.PHONY: all figures test fmt lint bench build clean

all: figures

build:
	$(CARGO) build --release --locked

figures: build
	./target/release/planfig figures $(SCENES) --out $(OUT)

test:
	$(CARGO) fmt --all -- --check
	$(CARGO) clippy --all-targets --locked -- -D warnings
	$(CARGO) test --locked

fmt:
	$(CARGO) fmt --all

bench:
	$(CARGO) bench --locked

clean:
	$(CARGO) clean
	find $(OUT) -mindepth 1 ! -name .gitignore -delete
