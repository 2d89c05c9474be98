// The pictures of a recognition, as the paper draws them: Figure 11 (the segmentation's stages),
// Figure 12 (the PC-model as sampled and after MLS and VoxelGrid) and Figure 8 (the OPRANSAC
// coarse and the ICP refined alignments over the chosen cluster).
#pragma once

#include <Eigen/Core>
#include <filesystem>

#include "core/geometry/camera.h"
#include "core/perception/recognizer.h"

namespace restock {

/// Writes stage1_scene.png .. stage4_clusters.png, model_sampled.png, model_prepared.png and, when
/// a cluster was chosen, alignment_opransac.png and alignment_icp.png into `out`. `scene_B` is the
/// whole capture in the base frame, `camera_B` the camera's position there (the views look from
/// behind it). Throws RestockError naming the file it cannot write.
void WriteRecognitionPictures(const std::filesystem::path& out, const PointCloud& scene_B,
                              const SceneSegmentation& segmentation, const OrientedCloud& raw_model,
                              const DescribedCloud& model, const Recognition& recognition,
                              const Eigen::Vector3d& camera_B);

}  // namespace restock
