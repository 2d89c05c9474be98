// `restock assets`: regenerates the products' CAD models (STL) and PC-models (PCD).
#include <iostream>
#include <memory>

#include "cli/verbs.h"
#include "core/catalog/product_assets.h"
#include "sim/world/world.h"

namespace restock {

void AddAssetsVerb(CLI::App& app) {
  auto* verb = app.add_subcommand("assets", "Write every product's mesh (STL) and PC-model (PCD) "
                                            "from the catalogs in assets/products/");
  auto sets = std::make_shared<std::vector<int>>(std::vector<int>{1, 2});
  verb->add_option("--set", *sets, "Object sets to generate (default: 1 2)");
  verb->callback([sets] {
    const std::string assets = DefaultWorldPaths().assets_dir;
    for (int id : *sets) {
      auto catalog = LoadCatalog(CatalogPath(assets, id));
      if (!catalog.ok()) throw RestockError(catalog.error());
      const Status s = WriteProductAssets(catalog.value());
      if (!s.ok()) throw RestockError(s.error());
      std::cout << "set " << id << ": " << catalog.value().products.size() << " products written under "
                << assets << "/products/set" << id << "\n";
    }
  });
}

}  // namespace restock
