# make install: the runtime tree under $(DESTDIR)$(PREFIX) (default /opt/partus): bin/ (the
# programs of BINARIES built in $(BUILD)), assets/ (scenarios and their data), web/dist/ (the viewer, when built),
# deploy/ (the unit, the nginx site, the sample configuration). deploy/README.md, "Deployment".
PREFIX ?= /opt/partus
INSTALL_ROOT = $(DESTDIR)$(PREFIX)

.PHONY: install
install: $(BINARIES)
	install -d $(INSTALL_ROOT)/bin $(INSTALL_ROOT)/assets $(INSTALL_ROOT)/web/dist $(INSTALL_ROOT)/deploy/nginx
	install -m 0755 $(filter-out %.a,$(filter $(BUILD)/%,$(BINARIES))) $(INSTALL_ROOT)/bin/
	cp -R assets/scenarios assets/data $(INSTALL_ROOT)/assets/
	if [ -d web/dist ]; then cp -R web/dist/. $(INSTALL_ROOT)/web/dist/; fi
	install -m 0644 deploy/partusd.service deploy/partusd.example.json deploy/README.md $(INSTALL_ROOT)/deploy/
	install -m 0644 deploy/nginx/partus.conf $(INSTALL_ROOT)/deploy/nginx/
