# deps.mk: the Debian packages the build and the tests need, installed when missing (make deps,
# make tool-deps), and the explorer's browser side from the npm registry.

DEBIAN_PKGS := gcc g++ make pkg-config libgsl-dev libinih-dev libcmocka-dev libglpk-dev libcgal-dev libgmp-dev \
               libmpfr-dev libplplot-dev plplot-driver-cairo fonts-dejavu-core libpng-dev libnlopt-dev libmicrohttpd-dev libwslay-dev libhdf5-dev nettle-dev libopenmpi-dev openmpi-bin chromium python3-numpy \
               python3-pytest python3-h5py python3-matplotlib python3-venv python3-pip clang-format
# the fuzzers (make fuzz) and the sanitizers' leak checker (make check SANITIZE=1)
TOOL_PKGS   := afl++ clang libclang-rt-14-dev

deps:
	@$(MAKE) --no-print-directory install-pkgs PKGLIST="$(DEBIAN_PKGS)"
	@$(MAKE) --no-print-directory web-deps

# the explorer's browser side (three.js) and its test driver (playwright-core), pinned in web/package-lock.json
web-deps:
	@command -v npm > /dev/null || $(MAKE) --no-print-directory install-pkgs PKGLIST="nodejs npm"
	@if [ ! -f web/node_modules/three/build/three.module.js ] || [ ! -d web/node_modules/playwright-core ]; then \
	  echo "installing web/node_modules (npm ci)"; cd web && npm ci --no-audit --no-fund --loglevel=error; fi

tool-deps:
	@$(MAKE) --no-print-directory install-pkgs PKGLIST="$(TOOL_PKGS)"

install-pkgs:
	@missing=""; for p in $(PKGLIST); do dpkg -s $$p >/dev/null 2>&1 || missing="$$missing $$p"; done; \
	if [ -n "$$missing" ]; then \
	  echo "installing:$$missing"; \
	  SUDO=""; [ "$$(id -u)" = 0 ] || SUDO=sudo; \
	  $$SUDO apt-get update -qq && DEBIAN_FRONTEND=noninteractive $$SUDO apt-get install -y -qq --no-install-recommends $$missing; \
	else echo "deps: all Debian packages present ($(words $(PKGLIST)))"; fi
