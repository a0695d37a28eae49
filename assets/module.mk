# Anatomy data that is not committed: `make fetch-anatomy` downloads the public release of the
# Visible Human Female pelvis (HRA 3D reference organ "Pelvis, Female", CC BY 4.0,
# https://doi.org/10.48539/HBM427.CCRP.887) into assets/anatomy/vhf, where the engine finds it
# (pt_anatomy_dir; PARTUS_ANATOMY_DIR overrides). Without internet it copies the local mirror.
ANATOMY_URLS ?= https://github.com/hubmapconsortium/ccf-releases/raw/main/v1.3/models/VH_F_Pelvis.glb \
                https://cdn.humanatlas.io/hra-releases/v1.2/models/VH_F_Pelvis.glb
ANATOMY_MIRROR ?= ../shared/anatomy/vhf-pelvis
ANATOMY_DEST := assets/anatomy/vhf

.PHONY: fetch-anatomy
fetch-anatomy:
	@mkdir -p $(ANATOMY_DEST)
	@got=""; for u in $(ANATOMY_URLS); do \
	  echo "fetch-anatomy: downloading $$u"; \
	  if curl -fsSL --connect-timeout 10 --max-time 300 -o $(ANATOMY_DEST)/VH_F_Pelvis.glb.part "$$u"; then \
	    mv $(ANATOMY_DEST)/VH_F_Pelvis.glb.part $(ANATOMY_DEST)/VH_F_Pelvis.glb; got=$$u; break; \
	  fi; \
	  echo "fetch-anatomy: download failed: $$u"; \
	done; \
	rm -f $(ANATOMY_DEST)/VH_F_Pelvis.glb.part; \
	if [ -n "$$got" ]; then \
	  printf 'VH_F_Pelvis.glb from %s\nKristen Browne; Heidi Schlehlein. 3D Reference Organ for Pelvis, Female v1.2. HuBMAP, 2022.\nhttps://doi.org/10.48539/HBM427.CCRP.887  Licence: CC BY 4.0\n' "$$got" > $(ANATOMY_DEST)/ATTRIBUTION.txt; \
	  echo "fetch-anatomy: saved the public release in $(ANATOMY_DEST) (GLB only: full resolution)"; \
	elif [ -d "$(ANATOMY_MIRROR)" ]; then \
	  echo "fetch-anatomy: NO DOWNLOAD (no internet?); copying the local mirror $(ANATOMY_MIRROR) into $(ANATOMY_DEST) instead"; \
	  install -m 644 $(ANATOMY_MIRROR)/VH_F_Pelvis.glb $(ANATOMY_MIRROR)/VH_F_*.obj $(ANATOMY_MIRROR)/*.json $(ANATOMY_MIRROR)/*.md $(ANATOMY_DEST)/ && \
	  echo "fetch-anatomy: copied $$(ls $(ANATOMY_DEST) | wc -l) files from the mirror"; \
	else \
	  echo "fetch-anatomy: download failed and there is no mirror at $(ANATOMY_MIRROR) (set ANATOMY_MIRROR=DIR)"; exit 1; \
	fi
