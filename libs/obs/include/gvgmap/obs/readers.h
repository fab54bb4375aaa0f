/* gvgmap: all the input readers (rawlog, CARMEN) and openInput(). */
#pragma once

#include <gvgmap/obs/CCarmenLogReader.h>
#include <gvgmap/obs/CInputReader.h>
#include <gvgmap/obs/CRawlogReader.h>
