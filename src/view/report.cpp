#include "lvstab/view/report.h"

namespace lvstab::view {

using nlohmann::json;

namespace {

json tableJson(const Table& t) { return {{"columns", t.columns}, {"rows", t.rows}}; }

json figureJson(const Figure& f) {
  return {{"id", f.id},
          {"title", f.title},
          {"caption", f.caption},
          {"traces", f.traces.is_null() ? json::array() : f.traces},
          {"layout", f.layout.is_null() ? json::object() : f.layout}};
}

}  // namespace

json Report::toJson() const {
  json sections_json = json::array();
  for (const Section& s : sections) {
    json tables = json::array();
    for (const Table& t : s.tables) tables.push_back(tableJson(t));
    json figures = json::array();
    for (const Figure& f : s.figures) figures.push_back(figureJson(f));
    sections_json.push_back(
        {{"title", s.title}, {"text", s.text}, {"tables", tables}, {"figures", figures}});
  }
  return {{"title", title}, {"model", model_path}, {"sections", sections_json}};
}

int Report::figureCount() const {
  int n = 0;
  for (const Section& s : sections) n += static_cast<int>(s.figures.size());
  return n;
}

json lineTrace(const std::string& name, const std::vector<double>& x,
               const std::vector<double>& y) {
  return {{"type", "scatter"}, {"mode", "lines"}, {"name", name}, {"x", x}, {"y", y}};
}

json markerTrace(const std::string& name, const std::vector<double>& x,
                 const std::vector<double>& y, const std::vector<std::string>& text) {
  json t = {{"type", "scatter"}, {"mode", "markers"}, {"name", name}, {"x", x}, {"y", y}};
  if (!text.empty()) {
    t["text"] = text;
    t["hoverinfo"] = "text+name";
  }
  return t;
}

}  // namespace lvstab::view
