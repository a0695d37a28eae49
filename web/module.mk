# The browser viewer: web/src bundled by esbuild (from web/node_modules, installed by
# deploy/install-deps.sh with npm ci) into web/dist, which partusd serves.
WEB_DIST := web/dist/index.html
WEB_SRC := $(wildcard web/src/*.js web/src/*.css) web/index.html web/build.mjs protocol/js/partus-proto.mjs

$(WEB_DIST): $(WEB_SRC) web/package-lock.json
	@test -x web/node_modules/.bin/esbuild || { echo "web: web/node_modules is missing; run deploy/install-deps.sh (npm ci in web/)" >&2; exit 1; }
	node web/build.mjs web/dist

# `make web` (used by make run) builds the viewer alone.
.PHONY: web
web: $(WEB_DIST)

BINARIES += $(WEB_DIST)
