# Interpreters and systems (included from the Makefile).

.PHONY: check-cross check-provenance print-venv

# The other interpreter: OTHER_PYTHON=/path/to/python3.X, else the scripts pick
# 3.13 or 3.11 (whichever the default environment is not; check-provenance:
# 3.13) from pyenv or PATH.
OTHER_PYTHON ?=

check-cross: $(ENV_STAMP) | system-deps ## a clean build on OTHER_PYTHON= must give the same HTML and PDF text
	$(PY) .ci/check_cross_python.py $(if $(OTHER_PYTHON),--python $(OTHER_PYTHON))

check-provenance: $(ENV_STAMP) | system-deps ## RUNS (default 5) clean builds on OTHER_PYTHON= (3.13): every provenance line the same
	$(PY) bench/provenance_runs.py --runs $(RUNS) $(if $(OTHER_PYTHON),--python $(OTHER_PYTHON))

print-venv: ## print the environment directory of PYTHON (.venv or .venv-X.Y)
	@echo $(VENV)

# --- system packages on machines without apt-get --------------------------
# The equivalents of apt.txt (README, "Other systems"). TeX Live collections as
# in apt.txt; TLMGR_PACKAGES is what the PDF build reads (tests/test_env.py
# checks it against the build's .fls), for a TeX Live installed by hand.
DNF_PACKAGES    := texlive-collection-xetex texlive-collection-latexextra texlive-collection-fontsrecommended \
                   texlive-collection-fontsextra texlive-collection-plaingeneric latexmk \
                   gnu-free-serif-fonts gnu-free-sans-fonts gnu-free-mono-fonts poppler-utils chromium git make util-linux
PACMAN_PACKAGES := texlive-xetex texlive-latexextra texlive-fontsrecommended texlive-fontsextra \
                   texlive-plaingeneric texlive-binextra gnu-free-fonts poppler chromium git make util-linux
BREW_PACKAGES   := poppler make flock
BREW_CASKS      := basictex google-chrome
TLMGR_PACKAGES  := xetex latexmk gnu-freefont lm-math fontawesome5 fontspec unicode-math polyglossia \
                   ucharclasses amsfonts amsmath atbegshi atveryend auxhook bbm-macros bigintcalc bitset \
                   booktabs capt-of changepage cm cmap colortbl ellipse etexcmds etoolbox fancyhdr fancyvrb \
                   float fncychap fontname framed geometry gettitlestring graphics graphics-cfg graphics-def \
                   hycolor hyperref iftex infwarerr intcalc jknapltx kvdefinekeys kvoptions kvsetkeys \
                   l3backend l3kernel l3packages latex letltxmacro ltxcmds makecmds needspace oberdiek \
                   parskip pdfescape pdftexcmds pgf pgfplots pict2e refcount rerunfilecheck rsfs stringenc \
                   tabulary titlesec tools uniquecounter upquote url varwidth wrapfig xcolor xkeyval zapfding
# One line: what to run on this machine to get the missing commands ($(MISSING)).
system-hint:
	@case "$(PKG_MANAGER)" in \
	  dnf)    echo "error: missing $(MISSING); install them with: sudo dnf install -y $(strip $(DNF_PACKAGES))" ;; \
	  pacman) echo "error: missing $(MISSING); install them with: sudo pacman -S --needed $(strip $(PACMAN_PACKAGES))" ;; \
	  brew)   echo "error: missing $(MISSING); install them with: brew install $(BREW_PACKAGES) && brew install --cask $(BREW_CASKS) && sudo tlmgr install $(strip $(TLMGR_PACKAGES)) (then CHROMIUM=\"/Applications/Google Chrome.app/Contents/MacOS/Google Chrome\")" ;; \
	  *)      echo "error: missing $(MISSING); install TeX Live (scheme-basic) and then: tlmgr install $(strip $(TLMGR_PACKAGES)); plus poppler (pdftoppm) and Chromium or Chrome (CHROMIUM=/path/to/it)" ;; \
	esac >&2
