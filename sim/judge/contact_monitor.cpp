#include "sim/judge/contact_monitor.h"

#include <algorithm>

#include "sim/world/chain_from_mjcf.h"

namespace restock {
namespace {

std::string GeomOrBodyName(const mjModel* m, int geom) {
  const char* g = mj_id2name(m, mjOBJ_GEOM, geom);
  if (g) return g;
  const char* b = mj_id2name(m, mjOBJ_BODY, m->geom_bodyid[geom]);
  return b ? b : "geom " + std::to_string(geom);
}

bool StartsWithAny(const std::string& name, const std::vector<std::string>& prefixes) {
  return std::any_of(prefixes.begin(), prefixes.end(), [&](const std::string& p) { return name.rfind(p, 0) == 0; });
}

}  // namespace

Press LargestPress(const World& w, int held_body, const PressRules& rules) {
  const mjModel* m = w.model();
  const mjData* d = w.data();
  const int base = w.ids().base_body;
  std::vector<int> stock;
  for (const auto& p : w.ids().products)
    if (p.role == "shelf") stock.push_back(p.body);
  auto is_stock = [&](int body) { return std::find(stock.begin(), stock.end(), body) != stock.end(); };
  // A fixture is a named geom of the world body; the held product may rest on its supports.
  auto is_fixture = [&](int geom, bool for_held) {
    if (m->geom_bodyid[geom] != 0) return false;
    const char* n = mj_id2name(m, mjOBJ_GEOM, geom);
    if (!n || !StartsWithAny(n, rules.fixture_prefixes)) return false;
    return !(for_held && std::find(rules.held_supports.begin(), rules.held_supports.end(), n) != rules.held_supports.end());
  };
  Press out;
  for (int i = 0; i < d->ncon; ++i) {
    const mjContact& c = d->contact[i];
    const int b1 = m->geom_bodyid[c.geom1], b2 = m->geom_bodyid[c.geom2];
    auto presses = [&](int body, int other_geom, int other_body) {
      if (IsInSubtree(m, body, base)) return is_stock(other_body) || is_fixture(other_geom, false);
      if (body == held_body && held_body >= 0) return is_stock(other_body) || is_fixture(other_geom, true);
      return false;
    };
    if (!presses(b1, c.geom2, b2) && !presses(b2, c.geom1, b1)) continue;
    mjtNum f6[6];
    mj_contactForce(m, d, i, f6);
    if (f6[0] > out.force_n) {
      out.force_n = f6[0];
      out.pair = GeomOrBodyName(m, c.geom1) + " / " + GeomOrBodyName(m, c.geom2);
    }
  }
  return out;
}

std::vector<Touch> RobotTouches(const World& w, int held_body) {
  const mjModel* m = w.model();
  const mjData* d = w.data();
  const int base = w.ids().base_body;
  auto is_product = [&](int body) {
    return body != held_body &&
           std::any_of(w.ids().products.begin(), w.ids().products.end(), [&](const auto& p) { return p.body == body; });
  };
  auto is_toucher = [&](int body) { return IsInSubtree(m, body, base) || (held_body >= 0 && body == held_body); };
  std::vector<Touch> out;
  for (int i = 0; i < d->ncon; ++i) {
    const mjContact& c = d->contact[i];
    const int b1 = m->geom_bodyid[c.geom1], b2 = m->geom_bodyid[c.geom2];
    if (is_toucher(b1) && is_product(b2)) out.push_back({b2, GeomOrBodyName(m, c.geom1)});
    if (is_toucher(b2) && is_product(b1)) out.push_back({b1, GeomOrBodyName(m, c.geom2)});
  }
  return out;
}

}  // namespace restock
