# MRPT observation classes + input readers, built as libgvgmap-plugin.so so
# that stock MRPT apps (rawlog-edit -p, RawLogViewer -l, ...) can load it.
gvgmap_add_library(obs OUTPUT_NAME gvgmap-plugin
  DEPS gvgmap-gvg mrpt::obs mrpt::io mrpt::serialization)
