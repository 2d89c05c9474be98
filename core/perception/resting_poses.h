// Ours: hypotheses for a product standing on the support plane (stage 2's plane), beside
// OPRANSAC's feature triangles. A box seen edge-on shows one narrow flat face whose FPFH features
// are alike everywhere on the model's flat faces; triangles drawn from it rarely pair with the
// right model points, while its pose is plain from the geometry: the product rests on one of its
// faces, its top is as high as the model is tall that way up, and its side faces give its yaw
// (docs/perception.md, "Resting-pose starts").
#pragma once

#include <Eigen/Geometry>
#include <vector>

#include "core/perception/perception_types.h"
#include "core/perception/pipeline_config.h"

namespace restock {

/// Poses of `model` (its own frame, axes along its faces as the catalog writes them) resting on
/// `view.support_plane` where `cluster` (scene frame, with normals) stands: each of the model's six
/// faces down whose height matches the cluster's top within `config.height_tolerance_m`, turned to
/// the four yaws the cluster's side-face normals allow, slid so that the side the camera would see
/// lies on the cluster, then settled by a short ICP of that side. Deterministic; empty when the
/// view has no support plane, the cluster has no normals, or no face matches.
std::vector<Eigen::Matrix4f> RestingPoseStarts(const OrientedCloud& model, const OrientedCloud& cluster,
                                               const Viewpoint& view, const RestingStartsConfig& config);

/// `X_CM` moved along the support plane's normal until the model's lowest point lies on
/// `view.support_plane` (ours): a product on a tray stands on it, while ICP on a partly hidden
/// cluster lets a look-alike's model float up (or sink) by the difference in height, its misfit
/// hidden behind what occludes the cluster's foot. Unchanged when the view has no plane.
Eigen::Matrix4f RestOnSupport(const OrientedCloud& model, const Eigen::Matrix4f& X_CM, const Viewpoint& view);

}  // namespace restock
