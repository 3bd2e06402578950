#pragma once
/// \file render.h
/// \brief The render module in one include: images and PNG output, colourings and overlays,
///        the oblique 3D view, plan cuts and height maps.

#include <voxnav/render/colouring.h>
#include <voxnav/render/compose.h>
#include <voxnav/render/image.h>
#include <voxnav/render/oblique.h>
#include <voxnav/render/plan.h>
