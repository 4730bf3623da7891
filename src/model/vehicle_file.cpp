#include "lvstab/model/vehicle_file.h"

#include "lvstab/io/model_keys.h"

namespace lvstab::model {

namespace {
std::unique_ptr<io::Document> checkTopLevel(io::Document document) {
  auto doc = std::make_unique<io::Document>(std::move(document));
  const io::NodeView root = doc->root();
  if (root.allowOnlyKeys(io::modelKeys("model"))) {
    if (!root.has("structure") && !root.has("propulsion") && !root.has("flight")) {
      root.problem("a vehicle model needs at least one of 'structure', 'propulsion', 'flight'");
    }
    if (root.has("name")) (void)root.child("name").asString();
    (void)root.boolOr("allow_implausible", false);
  }
  doc->throwIfProblems();
  return doc;
}
}  // namespace

std::unique_ptr<io::Document> openVehicleFile(const std::filesystem::path& path) {
  return checkTopLevel(io::Document::loadFile(path));
}

std::unique_ptr<io::Document> openVehicleText(const std::string& text, const std::string& name) {
  return checkTopLevel(io::Document::fromString(text, name));
}

}  // namespace lvstab::model
