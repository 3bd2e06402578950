#pragma once
/// \file demo_office.h
/// \brief `voxnav demo --dataset office`: the paper's floor plan case (the Arboretum Professional
///        Centre, Figs. 7-10) on the three-storey office of datasets/office/.

#include <string>

#include "cli.h"

namespace voxnav::cli {

struct OfficeDemoOptions {
  std::string outDir = "out/demo";
  int downscale = 0;  ///< image pixels per voxel; 0: the config's (3, 4.572 cm voxels)
};

/// Draws the plans into `outDir`/plans (the generator, in-process), builds the model from them
/// with the floor plan builder, runs the paper's air-layer navigation and the pedestrian's
/// (distance fields to the main entrance and to both exits, nearest-exit labels, 20 routes each),
/// and writes the files, the pictures (Figs. 8-10) and report.md. Fills ctx.summary, including
/// "checks": the floor area per storey, the elevator hole's floor voxels, the exits reached.
void runOfficeDemo(Context& ctx, const OfficeDemoOptions& o);

}  // namespace voxnav::cli
