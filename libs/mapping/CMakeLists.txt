# The mapping pipeline behind gvgmap-build (and later gvgmap-explore):
# per-scan laser front-end + incremental GVG + outputs. Apps stay thin.
gvgmap_add_library(mapping DEPS gvgmap-obs gvgmap-topo gvgmap-gvg gvgmap-laser)
