// PCD files through PCL: organized scene clouds and PC-models with normals.
#pragma once

#include <string>
#include <vector>

#include "core/common/expected.h"
#include "core/geometry/camera.h"
#include "core/geometry/mesh.h"
#include "core/perception/perception_types.h"

namespace restock {

/// Writes a cloud as binary PCD (PointXYZ), keeping its organization (width x height, NaNs).
Status WritePcd(const PointCloud& cloud, const std::string& path);

/// Writes surface samples as binary_compressed PCD (PointNormal): the PC-model format.
Status WritePcd(const std::vector<SurfacePoint>& points, const std::string& path);

/// Reads any PCD PCL reads as XYZ (ASCII, binary, binary_compressed), organized or not.
Expected<PointCloud> ReadPcd(const std::string& path);

/// Reads a PC-model: finite points, with their normals when the file has normal_x/y/z fields.
/// Errors: missing file, unparsable file, no finite point.
Expected<OrientedCloud> ReadPcModel(const std::string& path);

}  // namespace restock
