#include "sim/cell/cell_body.h"

namespace restock {

CellBody::CellBody(const std::string& backend, std::unique_ptr<World> world, GlContext& gl, WithoutTruth without)
    : url_(backend), gl_(gl) {
  if (url_ == "sim") {
    world->Settle(kSceneSettleS);
    sim_ = std::make_unique<MujocoBackend>(std::move(world), &gl);
    return;
  }
  remote_ = ConnectRemoteCell(url_, *world);
  twin_ = std::move(world);
  const Status first = SyncTwin(*remote_, *twin_, url_);
  if (!first.ok() && first.error().code != ErrorCode::kNotFound) throw RestockError(first.error());
  if (!first.ok() && without == WithoutTruth::kRefuse)
    ThrowInvalid(first.error().message + ": a real cell's run cannot be judged from ground truth (docs/backend.md)");
  twin_synced_ = first.ok();
  if (!twin_synced_) twin_->Settle(kSceneSettleS);  // as the scenario describes it, for pictures only
  sync_ = [this] { return SyncTwin(*remote_, *twin_, url_); };
}

Renderer* CellBody::renderer() {
  if (sim_) return sim_->renderer();
  if (!twin_renderer_) twin_renderer_ = std::make_unique<Renderer>(gl_, *twin_);
  return twin_renderer_.get();
}

}  // namespace restock
