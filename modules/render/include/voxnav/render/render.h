#pragma once
/// \file render.h
/// \brief The render module in one include: images (core/image.h), colourings and overlays,
///        the oblique 3D view, plan cuts and height maps. PNG files: io/image_file.h.

#include <voxnav/core/image.h>
#include <voxnav/render/colouring.h>
#include <voxnav/render/compose.h>
#include <voxnav/render/oblique.h>
#include <voxnav/render/plan.h>
