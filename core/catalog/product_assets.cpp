#include "core/catalog/product_assets.h"

#include <filesystem>

#include "core/io/pcd_io.h"

namespace restock {

uint64_t PcModelSeed(int set_id, const std::string& label) {
  uint64_t h = 1469598103934665603ull ^ static_cast<uint64_t>(set_id);  // FNV-1a: stable everywhere
  for (unsigned char c : label) h = (h ^ c) * 1099511628211ull;
  return h;
}

Status WriteProductAssets(const ProductCatalog& catalog) {
  for (const auto& p : catalog.products) {
    std::error_code ec;
    std::filesystem::create_directories(std::filesystem::path(p.mesh_path).parent_path(), ec);
    const TriangleMesh mesh = ProductMesh(p);
    if (Status s = WriteStl(mesh, p.mesh_path); !s.ok()) return s;
    const size_t count = static_cast<size_t>(mesh.SurfaceArea() * kPcModelPointsPerSquareMetre);
    const auto points = SampleSurface(mesh, count, PcModelSeed(catalog.set_id, p.label));
    if (Status s = WritePcd(points, p.pc_model_path); !s.ok()) return s;
  }
  return Status::Ok();
}

}  // namespace restock
