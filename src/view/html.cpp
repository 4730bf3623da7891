#include "lvstab/view/html.h"

#include <string>
#include <string_view>

#include <fmt/format.h>

// The assets inlined by assets.S (generated from assets.S.in).
extern "C" {
extern const char lvstab_view_plotly_begin[];
extern const char lvstab_view_plotly_end[];
extern const char lvstab_view_plotly_license_begin[];
extern const char lvstab_view_plotly_license_end[];
}

namespace lvstab::view {

namespace {

std::string_view plotlySource() {
  return {lvstab_view_plotly_begin,
          static_cast<std::size_t>(lvstab_view_plotly_end - lvstab_view_plotly_begin)};
}

std::string_view plotlyLicense() {
  return {
      lvstab_view_plotly_license_begin,
      static_cast<std::size_t>(lvstab_view_plotly_license_end - lvstab_view_plotly_license_begin)};
}

std::string escapeHtml(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (const char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

/// JSON inside <script type="application/json">: "</" would end the element early.
std::string scriptSafe(const std::string& json_text) {
  std::string out;
  out.reserve(json_text.size());
  for (std::size_t i = 0; i < json_text.size(); ++i) {
    if (json_text[i] == '<' && i + 1 < json_text.size() && json_text[i + 1] == '/') {
      out += "<\\/";
      ++i;
    } else {
      out += json_text[i];
    }
  }
  return out;
}

/// A licence comment must not close itself early.
std::string commentSafe(std::string_view text) {
  std::string out(text);
  for (std::size_t p = out.find("*/"); p != std::string::npos; p = out.find("*/", p))
    out.replace(p, 2, "* /");
  return out;
}

constexpr std::string_view kStyle = R"(
body { font-family: system-ui, sans-serif; margin: 1.5em auto; max-width: 1200px; color: #222; }
h1 { font-size: 1.5em; } h2 { font-size: 1.25em; border-bottom: 1px solid #ccc; }
pre { background: #f6f6f6; padding: 0.8em; overflow-x: auto; font-size: 0.85em; }
table { border-collapse: collapse; margin: 0.8em 0; font-size: 0.85em; }
td, th { border: 1px solid #ccc; padding: 0.2em 0.6em; text-align: right; }
.figure { margin: 1em 0; } .plot { width: 100%; height: 460px; }
.caption { font-size: 0.85em; color: #555; margin: 0.2em 0 0 0; }
footer { font-size: 0.8em; color: #777; margin-top: 2em; }
)";

// Draws every section from the embedded data; sets window.lvstabRendered when done, and
// window.lvstabRenderMs to the time since navigation start (bench/report_render.mjs reads it
// and the performance marks of each phase).
constexpr std::string_view kScript = R"(
(function () {
  'use strict';
  performance.mark('lvstab:library');
  const data = JSON.parse(document.getElementById('lvstab-data').textContent);
  performance.mark('lvstab:data');
  const root = document.getElementById('report');
  const el = (tag, text, cls) => {
    const e = document.createElement(tag);
    if (text !== undefined) e.textContent = text;
    if (cls) e.className = cls;
    return e;
  };
  // The layout keys of every axis of a figure: those of its layout and of its traces ('x2' ->
  // 'xaxis2'; a trace without one is on 'xaxis', 'yaxis').
  const axesOf = (traces, layout) => {
    const axes = new Set(Object.keys(layout).filter((k) => /^[xy]axis[0-9]*$/.test(k)));
    for (const t of traces) {
      axes.add('xaxis' + (t.xaxis ? t.xaxis.slice(1) : ''));
      axes.add('yaxis' + (t.yaxis ? t.yaxis.slice(1) : ''));
    }
    return axes;
  };
  const drawn = [];
  for (const section of data.sections) {
    root.appendChild(el('h2', section.title));
    if (section.text) root.appendChild(el('pre', section.text));
    for (const t of section.tables) {
      const table = el('table');
      const head = table.insertRow();
      for (const c of t.columns) head.appendChild(el('th', c));
      for (const r of t.rows) {
        const row = table.insertRow();
        for (const v of r) row.insertCell().textContent = v;
      }
      root.appendChild(table);
    }
    for (const f of section.figures) {
      const box = el('div', undefined, 'figure');
      box.appendChild(el('h3', f.title));
      const plot = el('div', undefined, 'plot');
      plot.id = f.id;
      box.appendChild(plot);
      if (f.caption) box.appendChild(el('p', f.caption, 'caption'));
      root.appendChild(box);
      const layout = Object.assign({margin: {t: 30, r: 20}, hovermode: 'closest'}, f.layout);
      // Tick labels that overflow the plot are drawn, not hidden: plotly's default ('hide past
      // div') measures every tick label once more, about a third of the page's layouts.
      for (const a of axesOf(f.traces, layout)) {
        layout[a] = Object.assign({ticklabeloverflow: 'allow'}, layout[a]);
      }
      drawn.push(Plotly.newPlot(plot, f.traces, layout, {responsive: true}));
      performance.mark('lvstab:figure:' + f.id);
    }
  }
  Promise.all(drawn).then(() => {
    window.lvstabRenderMs = performance.now();
    window.lvstabRendered = true;
  });
})();
)";

}  // namespace

std::string plottingLibrary() { return LVSTAB_PLOTLY_LIBRARY; }

std::string renderHtml(const Report& report) {
  std::string page;
  page.reserve(plotlySource().size() + (1u << 20));
  page += "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n";
  // No request of any kind leaves the page: scripts and styles are inline only.
  page +=
      "<meta http-equiv=\"Content-Security-Policy\" content=\"default-src 'none'; "
      "script-src 'unsafe-inline' 'unsafe-eval'; style-src 'unsafe-inline'; "
      "img-src data: blob:; font-src data:\">\n";
  page += fmt::format("<title>{}</title>\n<style>{}</style>\n", escapeHtml(report.title), kStyle);
  page += fmt::format("<script>/*! {} — licence:\n{}*/\n", plottingLibrary(),
                      commentSafe(plotlyLicense()));
  page += plotlySource();
  page += "\n</script>\n</head>\n<body>\n";
  page += fmt::format("<h1>{}</h1>\n", escapeHtml(report.title));
  page += "<noscript>This report draws its tables and plots with JavaScript.</noscript>\n";
  page += "<div id=\"report\"></div>\n";
  page += fmt::format(
      "<footer>lvstab report of {}; plots drawn with {} (MIT licence, inlined)."
      "</footer>\n",
      escapeHtml(report.model_path), plottingLibrary());
  page += "<script type=\"application/json\" id=\"lvstab-data\">";
  page += scriptSafe(report.toJson().dump());
  page += "</script>\n<script>";
  page += kScript;
  page += "</script>\n</body>\n</html>\n";
  return page;
}

}  // namespace lvstab::view
