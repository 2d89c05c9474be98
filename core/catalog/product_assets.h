// The CAD to PC-model step of section 2.2: writes each product's mesh (STL) and a PC-model
// sampled from its surface (PCD with normals) where the catalog says they live.
#pragma once

#include <cstdint>

#include "core/catalog/product_catalog.h"

namespace restock {

/// Surface density of the PC-models: ~3.2 mm between neighbouring samples (ours; VoxelGrid
/// downsamples them to the scene's density later, paper step 5).
constexpr double kPcModelPointsPerSquareMetre = 100000.0;

/// Sample seed of a product: derived from its set and label so regenerating gives the same file.
uint64_t PcModelSeed(int set_id, const std::string& label);

/// Writes <label>.stl and <label>.pcd for every product of the catalog (directories created).
Status WriteProductAssets(const ProductCatalog& catalog);

}  // namespace restock
