// An analysis report as data: sections of text, tables and figures. Every figure is a list
// of plotly.js traces (x/y or z arrays) with a layout, so the HTML page (view/html.h) is a
// view of this data, and `toJson()` is exactly what the page plots.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace lvstab::view {

struct Table {
  std::vector<std::string> columns;
  std::vector<std::vector<std::string>> rows;
};

struct Figure {
  std::string id;  ///< unique in the report (the page's element id)
  std::string title;
  std::string caption;    ///< what is drawn, in words (units, conventions)
  nlohmann::json traces;  ///< plotly.js data: an array of traces
  nlohmann::json layout;  ///< plotly.js layout (axes, titles)
};

struct Section {
  std::string title;
  std::string text;  ///< preformatted (the command-line output: tables and verdict)
  std::vector<Table> tables;
  std::vector<Figure> figures;
};

struct Report {
  std::string title;
  std::string model_path;
  std::vector<Section> sections;

  /// {"title", "model", "sections": [{"title", "text", "tables", "figures": [...]}]}.
  [[nodiscard]] nlohmann::json toJson() const;
  [[nodiscard]] int figureCount() const;
};

/// A line trace of y against x (plotly `scatter`, mode `lines`).
nlohmann::json lineTrace(const std::string& name, const std::vector<double>& x,
                         const std::vector<double>& y);
/// A marker trace (plotly `scatter`, mode `markers`) with hover texts (may be empty).
nlohmann::json markerTrace(const std::string& name, const std::vector<double>& x,
                           const std::vector<double>& y, const std::vector<std::string>& text);

}  // namespace lvstab::view
