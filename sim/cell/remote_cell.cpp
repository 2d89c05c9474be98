#include "sim/cell/remote_cell.h"

#include "sim/cell/truth_snapshot.h"

namespace restock {

std::unique_ptr<RemoteBackend> ConnectRemoteCell(const std::string& url, const World& twin) {
  auto options = ParseRemoteUrl(url);
  if (!options.ok()) ThrowInvalid(options.error().message);
  if (!twin.scenario().faults.empty())
    ThrowInvalid("scenario '" + twin.scenario().file + "': its faults act on a simulator in this process; over '" + url +
                 "' inject faults on the link instead (docs/backend.md)");
  auto link = RemoteBackend::Connect(options.value());
  if (!link.ok()) throw RestockError(MakeError(link.error().code, "backend " + url + ": " + link.error().message));
  return std::move(link).value();
}

Status SyncTwin(RemoteBackend& cell, World& twin, const std::string& url) {
  auto state = cell.SimulatorState(cell.Now(), 2 * cell.Info().command_period_s);
  if (!state) return MakeError(ErrorCode::kNotFound, "backend " + url + " sends no simulator state (SIM_STATE)");
  if (Status s = ApplyTruth(*state, twin); !s.ok()) return MakeError(s.error().code, "backend " + url + ": " + s.error().message);
  return Status::Ok();
}

}  // namespace restock
