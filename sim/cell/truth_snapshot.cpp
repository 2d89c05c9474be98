#include "sim/cell/truth_snapshot.h"

#include <mujoco/mujoco.h>

#include <string>

#include "core/backend/simple_message.h"

namespace restock {
namespace {

using simple_message::ByteOrder;
using simple_message::Reader;
using simple_message::Writer;

constexpr uint32_t kMagic = 0x52535431;  // "RST1"

// Each array with its length: (pointer, count) in the order they are written.
struct StateField {
  mjtNum* data;
  int count;
  const char* name;
};

std::vector<StateField> StateFields(const mjModel* m, mjData* d) {
  return {{d->qpos, m->nq, "qpos"},         {d->qvel, m->nv, "qvel"},
          {d->act, m->na, "act"},           {d->ctrl, m->nu, "ctrl"},
          {d->qacc_warmstart, m->nv, "qacc_warmstart"}, {d->qfrc_applied, m->nv, "qfrc_applied"},
          {d->xfrc_applied, 6 * m->nbody, "xfrc_applied"}, {d->mocap_pos, 3 * m->nmocap, "mocap_pos"},
          {d->mocap_quat, 4 * m->nmocap, "mocap_quat"}};
}

}  // namespace

std::vector<uint8_t> EncodeTruth(const World& world) {
  const mjModel* m = world.model();
  mjData* d = const_cast<mjData*>(world.data());  // only read: StateFields lists pointers
  Writer w(ByteOrder::kLittleEndian);
  w.U32(kMagic);
  w.U32(static_cast<uint32_t>(world.scenario().seed));
  w.U32(static_cast<uint32_t>(world.scenario().seed >> 32));
  w.F64(d->time);
  for (const StateField& f : StateFields(m, d)) {
    w.U32(static_cast<uint32_t>(f.count));
    for (int i = 0; i < f.count; ++i) w.F64(f.data[i]);
  }
  return w.Take();
}

Status ApplyTruth(const std::vector<uint8_t>& bytes, World& twin) {
  const mjModel* m = twin.model();
  mjData* d = twin.data();
  Reader r(bytes, ByteOrder::kLittleEndian);
  if (r.U32() != kMagic) return MakeError(ErrorCode::kParseError, "simulator state: not a restock state (bad magic)");
  const uint64_t seed = r.U32() | (static_cast<uint64_t>(r.U32()) << 32);
  if (seed != twin.scenario().seed)
    return MakeError(ErrorCode::kInvalidArgument, "simulator state: the served world has seed " + std::to_string(seed) +
                                                      ", this twin of '" + twin.scenario().file + "' seed " +
                                                      std::to_string(twin.scenario().seed));
  const double time = r.F64();
  // Check every size before writing anything, so a mismatch leaves the twin as it was.
  Reader sizes = r;
  for (const StateField& f : StateFields(m, d)) {
    const uint32_t n = sizes.U32();
    if (sizes.failed() || n != static_cast<uint32_t>(f.count))
      return MakeError(ErrorCode::kInvalidArgument, std::string("simulator state: ") + f.name + " has " + std::to_string(n) +
                                                        " values, the twin of '" + twin.scenario().file + "' " +
                                                        std::to_string(f.count) + ": not the same scenario");
    sizes.Bytes(8 * static_cast<size_t>(n));
  }
  if (sizes.failed() || sizes.remaining() != 0) return MakeError(ErrorCode::kParseError, "simulator state: truncated or overlong");
  d->time = time;
  for (const StateField& f : StateFields(m, d)) {
    r.U32();
    for (int i = 0; i < f.count; ++i) f.data[i] = r.F64();
  }
  mj_forward(m, d);
  return Status::Ok();
}

}  // namespace restock
