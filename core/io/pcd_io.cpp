// The one translation unit that pulls in PCL's I/O headers for the core library.
#include "core/io/pcd_io.h"

#include <pcl/io/pcd_io.h>

#include "core/common/file_bytes.h"
#include "core/io/pcd_format.h"
#include <pcl/point_types.h>

#include <filesystem>

namespace restock {

Status WritePcd(const PointCloud& cloud, const std::string& path) {
  pcl::PointCloud<pcl::PointXYZ> out;
  out.width = cloud.width;
  out.height = cloud.height;
  out.is_dense = cloud.CountFinite() == cloud.points.size();
  out.points.resize(cloud.points.size());
  for (size_t i = 0; i < cloud.points.size(); ++i)
    out.points[i].getVector3fMap() = cloud.points[i];
  if (out.points.empty())
    return MakeError(ErrorCode::kInvalidArgument, "refusing to write empty cloud to '" + path + "'");
  if (pcl::io::savePCDFileBinary(path, out) != 0)
    return MakeError(ErrorCode::kNotFound, "cannot write PCD file '" + path + "'");
  return Status::Ok();
}

Status WritePcd(const std::vector<SurfacePoint>& points, const std::string& path) {
  pcl::PointCloud<pcl::PointNormal> out;
  out.width = static_cast<uint32_t>(points.size());
  out.height = 1;
  out.is_dense = true;
  out.points.resize(points.size());
  for (size_t i = 0; i < points.size(); ++i) {
    out.points[i].getVector3fMap() = points[i].position;
    out.points[i].getNormalVector3fMap() = points[i].normal;
  }
  if (out.points.empty())
    return MakeError(ErrorCode::kInvalidArgument, "refusing to write empty PC-model to '" + path + "'");
  if (pcl::io::savePCDFileBinaryCompressed(path, out) != 0)
    return MakeError(ErrorCode::kNotFound, "cannot write PCD file '" + path + "'");
  return Status::Ok();
}

namespace {

// A file decoded by our checked reader (core/io/pcd_format.h), before any library sees it.
Expected<PcdTable> CheckedTable(const std::string& path, const char* what) {
  if (!std::filesystem::exists(path))
    return MakeError(ErrorCode::kNotFound, std::string(what) + " file '" + path + "' does not exist");
  const PcdLimits limits;
  auto bytes = ReadFileBytes(path, limits.max_file_bytes);
  if (!bytes.ok()) return bytes.error();
  auto table = DecodePcd(bytes.value(), path, limits);
  if (!table.ok()) return table.error();
  for (const char* axis : {"x", "y", "z"}) {
    const int f = table.value().header.FieldIndex(axis);
    if (f < 0 || table.value().header.fields[f].count != 1)
      return MakeError(ErrorCode::kParseError, std::string(what) + " file '" + path + "' has no single-valued field '" +
                                                   axis + "'");
  }
  return table;
}

// The column of a single-valued field in the table's rows.
size_t Column(const PcdTable& t, const std::string& name) {
  size_t column = 0;
  for (const PcdField& f : t.header.fields) {
    if (f.name == name) return column;
    column += f.count;
  }
  return column;
}

}  // namespace

Expected<PointCloud> ReadPcd(const std::string& path) {
  auto table = CheckedTable(path, "PCD");
  if (!table.ok()) return table.error();
  const PcdTable& t = table.value();
  const size_t cx = Column(t, "x"), cy = Column(t, "y"), cz = Column(t, "z");
  PointCloud cloud;
  cloud.width = static_cast<int>(t.header.width);
  cloud.height = static_cast<int>(t.header.height);
  cloud.points.reserve(t.header.points);
  for (uint64_t p = 0; p < t.header.points; ++p) {
    const double* row = t.values.data() + p * t.stride;
    cloud.points.emplace_back(row[cx], row[cy], row[cz]);
  }
  return cloud;
}

Expected<OrientedCloud> ReadPcModel(const std::string& path) {
  auto table = CheckedTable(path, "PC-model");
  if (!table.ok()) return table.error();
  const PcdTable& t = table.value();
  const size_t cx = Column(t, "x"), cy = Column(t, "y"), cz = Column(t, "z");
  const bool has_normals = t.header.FieldIndex("normal_x") >= 0 && t.header.FieldIndex("normal_y") >= 0 &&
                           t.header.FieldIndex("normal_z") >= 0;
  const size_t nx = Column(t, "normal_x"), ny = Column(t, "normal_y"), nz = Column(t, "normal_z");
  OrientedCloud out;
  for (uint64_t p = 0; p < t.header.points; ++p) {
    const double* row = t.values.data() + p * t.stride;
    const Eigen::Vector3f point(row[cx], row[cy], row[cz]);
    if (!point.allFinite()) continue;
    if (has_normals) {
      const Eigen::Vector3f normal(row[nx], row[ny], row[nz]);
      if (!normal.allFinite()) continue;
      out.normals.push_back(normal.normalized());
    }
    out.points.push_back(point);
  }
  if (out.points.empty())
    return MakeError(ErrorCode::kInvalidArgument, "PC-model file '" + path + "' holds no finite point");
  return out;
}

}  // namespace restock
