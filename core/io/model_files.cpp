// PCL translation unit for reading users' model files.
#include "core/io/model_files.h"

#include <pcl/features/normal_3d.h>
#include <pcl/point_types.h>

#include <algorithm>
#include <filesystem>
#include <map>

#include "core/catalog/product_assets.h"
#include "core/common/file_bytes.h"
#include "core/io/mesh_formats.h"
#include "core/io/pcd_io.h"

namespace restock {
namespace fs = std::filesystem;

namespace {

std::string Lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

// A cloud without normals: estimate them from 20 neighbours and turn them away from the centroid
// (right for the convex-ish products of a store; reported to the caller).
void EstimateOutwardNormals(OrientedCloud& c) {
  auto cloud = pcl::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  cloud->resize(c.size());
  Eigen::Vector3f centroid = Eigen::Vector3f::Zero();
  for (size_t i = 0; i < c.size(); ++i) {
    (*cloud)[i].getVector3fMap() = c.points[i];
    centroid += c.points[i];
  }
  centroid /= static_cast<float>(c.size());
  pcl::NormalEstimation<pcl::PointXYZ, pcl::Normal> ne;
  ne.setInputCloud(cloud);
  ne.setKSearch(20);
  pcl::PointCloud<pcl::Normal> normals;
  ne.compute(normals);
  c.normals.resize(c.size());
  for (size_t i = 0; i < c.size(); ++i) {
    Eigen::Vector3f n = normals[i].getNormalVector3fMap();
    if (!n.allFinite()) n = (c.points[i] - centroid).normalized();
    if (n.dot(c.points[i] - centroid) < 0) n = -n;
    c.normals[i] = n.normalized();
  }
}

}  // namespace

Expected<TriangleMesh> ReadMeshFile(const std::string& path) {
  const std::string ext = Lower(fs::path(path).extension().string());
  if (ext == ".stl") return ReadStl(path);
  if (ext != ".obj" && ext != ".ply")
    return MakeError(ErrorCode::kInvalidArgument, "mesh file '" + path + "': unknown extension (STL, OBJ, PLY)");
  auto bytes = ReadFileBytes(path, kMaxMeshFileBytes);
  if (!bytes.ok()) return bytes.error();
  return ext == ".obj" ? DecodeObj(bytes.value(), path) : DecodePly(bytes.value(), path);
}

Expected<std::vector<LabelledModel>> LoadModels(const std::vector<std::string>& paths) {
  std::vector<std::string> files;
  for (const auto& p : paths) {
    if (!fs::exists(p)) return MakeError(ErrorCode::kNotFound, "model path '" + p + "' does not exist");
    if (fs::is_directory(p)) {
      // In a folder a PC-model (PCD) stands for the mesh of the same name, its CAD source.
      std::map<std::string, std::string> by_label;
      for (const auto& e : fs::directory_iterator(p)) {
        const std::string ext = Lower(e.path().extension().string());
        if (ext != ".pcd" && ext != ".stl" && ext != ".obj" && ext != ".ply") continue;
        auto& chosen = by_label[e.path().stem().string()];
        if (chosen.empty() || ext == ".pcd") chosen = e.path().string();
      }
      std::vector<std::string> found;
      for (const auto& kv : by_label) found.push_back(kv.second);
      if (found.empty()) return MakeError(ErrorCode::kNotFound, "model folder '" + p + "' holds no PCD, STL, OBJ or PLY file");
      files.insert(files.end(), found.begin(), found.end());
    } else {
      files.push_back(p);
    }
  }
  std::vector<LabelledModel> out;
  for (const auto& f : files) {
    LabelledModel m;
    m.label = fs::path(f).stem().string();
    m.path = f;
    for (const auto& other : out)
      if (other.label == m.label)
        return MakeError(ErrorCode::kInvalidArgument, "two models are labelled '" + m.label + "': '" + other.path +
                                                          "' and '" + f + "'");
    if (Lower(fs::path(f).extension().string()) == ".pcd") {
      auto pc = ReadPcModel(f);
      if (!pc.ok()) return pc.error();
      m.cloud = std::move(pc).value();
      if (m.cloud.normals.size() != m.cloud.size()) {
        if (m.cloud.size() < 20)
          return MakeError(ErrorCode::kInvalidArgument, "PC-model '" + f + "' has only " + std::to_string(m.cloud.size()) + " points");
        EstimateOutwardNormals(m.cloud);
        m.normals_estimated = true;
      }
    } else {
      auto mesh = ReadMeshFile(f);
      if (!mesh.ok()) return mesh.error();
      const double area = mesh.value().SurfaceArea();
      const size_t count = static_cast<size_t>(area * kPcModelPointsPerSquareMetre);
      if (count < 100)
        return MakeError(ErrorCode::kInvalidArgument, "mesh '" + f + "' has a surface of " + std::to_string(area) +
                                                          " m^2: is it in metres?");
      for (const auto& s : SampleSurface(mesh.value(), count, PcModelSeed(0, m.label))) {
        m.cloud.points.push_back(s.position);
        m.cloud.normals.push_back(s.normal);
      }
    }
    out.push_back(std::move(m));
  }
  if (out.empty()) return MakeError(ErrorCode::kNotFound, "no model given");
  return out;
}

}  // namespace restock
