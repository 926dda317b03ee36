# planfig — the two commands most users need:
#   make figures   run the paper's experiments and write every figure, chart (PNG, SVG, PDF) and
#                  the report to out/
#   make paper     examples/latex/paper.tex with pdflatex into out/paper.pdf (after make figures)
#   make test      formatting, lints and the full test suite
CARGO ?= cargo
SCENES ?= scenes
OUT ?= out
# Every figure and chart as PNG, SVG and vector PDF (planfig's own default is PNG figures
# and PNG + SVG charts); SIZE (e.g. ieee-column) sizes them for print.
FORMATS ?= png,svg,pdf
SIZE ?=

.PHONY: all figures paper test fmt lint bench build clean

all: figures

build:
	$(CARGO) build --release --locked

figures: build
	./target/release/planfig figures $(SCENES) --out $(OUT) --formats $(FORMATS) $(if $(SIZE),--size $(SIZE))

# pdflatex finds out/'s tables and figures through TEXINPUTS (a trailing ':' keeps the
# system paths); it runs twice for the cross-references, in a scratch folder, and only
# paper.pdf is copied into out/. A LaTeX error stops it (exit 1) with the log's error lines.
PAPER ?= examples/latex/paper.tex
paper:
	@command -v pdflatex >/dev/null || { echo "make paper: pdflatex not found (apt-get install texlive-latex-base texlive-latex-recommended)" >&2; exit 2; }
	@test -f $(OUT)/tables/summary.tex || { echo "make paper: $(OUT)/tables/summary.tex missing (run make figures first)" >&2; exit 2; }
	@tmp=$$(mktemp -d) && trap 'rm -rf "$$tmp"' EXIT && \
	for pass in 1 2; do \
	  TEXINPUTS="$(abspath $(OUT)):" pdflatex -interaction=nonstopmode -halt-on-error \
	    -output-directory "$$tmp" $(PAPER) >"$$tmp/pdflatex.out" 2>&1 || \
	    { grep -A8 '^!' "$$tmp/pdflatex.out" >&2 || tail -40 "$$tmp/pdflatex.out" >&2; exit 1; }; \
	done && cp "$$tmp/$$(basename $(PAPER) .tex).pdf" $(OUT)/paper.pdf && echo "wrote $(OUT)/paper.pdf"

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
