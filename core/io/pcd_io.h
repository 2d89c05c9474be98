// PCD files through PCL: organized scene clouds and PC-models with normals.
#pragma once

#include <string>
#include <vector>

#include "core/common/expected.h"
#include "core/geometry/camera.h"
#include "core/geometry/mesh.h"

namespace restock {

/// Writes a cloud as binary PCD (PointXYZ), keeping its organization (width x height, NaNs).
Status WritePcd(const PointCloud& cloud, const std::string& path);

/// Writes surface samples as binary_compressed PCD (PointNormal): the PC-model format.
Status WritePcd(const std::vector<SurfacePoint>& points, const std::string& path);

/// Reads any PCD PCL reads as XYZ (ASCII, binary, binary_compressed), organized or not.
Expected<PointCloud> ReadPcd(const std::string& path);

}  // namespace restock
