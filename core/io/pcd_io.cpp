// The one translation unit that pulls in PCL's I/O headers for the core library.
#include "core/io/pcd_io.h"

#include <pcl/io/pcd_io.h>
#include <pcl/conversions.h>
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

Expected<PointCloud> ReadPcd(const std::string& path) {
  if (!std::filesystem::exists(path))
    return MakeError(ErrorCode::kNotFound, "PCD file '" + path + "' does not exist");
  pcl::PointCloud<pcl::PointXYZ> in;
  if (pcl::io::loadPCDFile(path, in) != 0)
    return MakeError(ErrorCode::kParseError, "PCD file '" + path + "' could not be parsed");
  PointCloud cloud;
  cloud.width = static_cast<int>(in.width);
  cloud.height = static_cast<int>(in.height);
  cloud.points.reserve(in.points.size());
  for (const auto& p : in.points) cloud.points.emplace_back(p.x, p.y, p.z);
  return cloud;
}

Expected<OrientedCloud> ReadPcModel(const std::string& path) {
  if (!std::filesystem::exists(path))
    return MakeError(ErrorCode::kNotFound, "PC-model file '" + path + "' does not exist");
  pcl::PCLPointCloud2 blob;
  if (pcl::io::loadPCDFile(path, blob) != 0)
    return MakeError(ErrorCode::kParseError, "PC-model file '" + path + "' could not be parsed as PCD");
  bool has_normals = false;
  for (const auto& f : blob.fields) has_normals = has_normals || f.name == "normal_x";
  OrientedCloud out;
  if (has_normals) {
    pcl::PointCloud<pcl::PointNormal> in;
    pcl::fromPCLPointCloud2(blob, in);
    for (const auto& p : in.points) {
      if (!p.getVector3fMap().allFinite() || !p.getNormalVector3fMap().allFinite()) continue;
      out.points.push_back(p.getVector3fMap());
      out.normals.push_back(p.getNormalVector3fMap().normalized());
    }
  } else {
    pcl::PointCloud<pcl::PointXYZ> in;
    pcl::fromPCLPointCloud2(blob, in);
    for (const auto& p : in.points)
      if (p.getVector3fMap().allFinite()) out.points.push_back(p.getVector3fMap());
  }
  if (out.points.empty())
    return MakeError(ErrorCode::kInvalidArgument, "PC-model file '" + path + "' holds no finite point");
  return out;
}

}  // namespace restock
