#pragma once
// A strict XML parse with expat for the artefact tests: well-formedness, and the elements and
// attributes the tests count (SVG rects, VTK Piece and DataArray).
#include <expat.h>

#include <map>
#include <string>
#include <vector>

namespace furrow::test {

struct XmlElement {
  std::string name;
  std::map<std::string, std::string> attributes;
  std::string text;  // character data directly inside
};

struct XmlDoc {
  bool ok = false;
  std::string error;
  std::vector<XmlElement> elements;  // in document order
  std::vector<const XmlElement*> named(const std::string& name) const {
    std::vector<const XmlElement*> out;
    for (const auto& e : elements)
      if (e.name == name) out.push_back(&e);
    return out;
  }
};

inline XmlDoc parse_xml(const std::string& text) {
  XmlDoc doc;
  struct State {
    XmlDoc* doc;
    std::vector<std::size_t> open;
  } st{&doc, {}};
  XML_Parser p = XML_ParserCreate("UTF-8");
  XML_SetUserData(p, &st);
  XML_SetElementHandler(
      p,
      [](void* u, const XML_Char* name, const XML_Char** atts) {
        auto* s = static_cast<State*>(u);
        XmlElement e;
        e.name = name;
        for (int i = 0; atts[i]; i += 2) e.attributes[atts[i]] = atts[i + 1];
        s->doc->elements.push_back(std::move(e));
        s->open.push_back(s->doc->elements.size() - 1);
      },
      [](void* u, const XML_Char*) { static_cast<State*>(u)->open.pop_back(); });
  XML_SetCharacterDataHandler(p, [](void* u, const XML_Char* s, int len) {
    auto* st = static_cast<State*>(u);
    if (!st->open.empty()) st->doc->elements[st->open.back()].text.append(s, len);
  });
  doc.ok = XML_Parse(p, text.data(), static_cast<int>(text.size()), 1) == XML_STATUS_OK;
  if (!doc.ok)
    doc.error = std::string(XML_ErrorString(XML_GetErrorCode(p))) + " at line " +
                std::to_string(XML_GetCurrentLineNumber(p));
  XML_ParserFree(p);
  return doc;
}

}  // namespace furrow::test
