// A small XML well-formedness checker for tests (no external parser): matching start/end tags,
// quoted attributes, known or numeric entities, comments, CDATA, processing instructions and one
// DOCTYPE. Returns an empty string if `text` is well formed, else a message with the byte offset.
#pragma once

#include <cctype>
#include <string>
#include <vector>

namespace quadlab::testing {

inline std::string xml_wellformed_error(const std::string& text) {
  std::vector<std::string> stack;
  std::size_t i = 0, roots = 0;
  const std::size_t n = text.size();
  auto err = [&](const std::string& what) { return what + " at byte " + std::to_string(i); };
  auto is_name = [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == ':' || c == '_' || c == '-' || c == '.';
  };
  auto check_entity = [&](std::size_t& k) -> bool {  // text[k] == '&'
    const std::size_t semi = text.find(';', k);
    if (semi == std::string::npos || semi - k > 12) return false;
    const std::string e = text.substr(k + 1, semi - k - 1);
    bool ok = e == "lt" || e == "gt" || e == "amp" || e == "quot" || e == "apos";
    if (!ok && e.size() > 1 && e[0] == '#') {
      ok = true;
      const bool hex = e[1] == 'x';
      for (std::size_t j = hex ? 2 : 1; j < e.size(); ++j) {
        ok = ok && (hex ? std::isxdigit(static_cast<unsigned char>(e[j])) : std::isdigit(static_cast<unsigned char>(e[j])));
      }
    }
    k = semi;
    return ok;
  };
  while (i < n) {
    if (text[i] != '<') {
      if (text[i] == '&' && !check_entity(i)) return err("bad entity");
      if (stack.empty() && !std::isspace(static_cast<unsigned char>(text[i]))) return err("text outside the root element");
      ++i;
      continue;
    }
    if (text.compare(i, 4, "<!--") == 0) {
      const auto e = text.find("-->", i + 4);
      if (e == std::string::npos) return err("unterminated comment");
      i = e + 3;
    } else if (text.compare(i, 9, "<![CDATA[") == 0) {
      const auto e = text.find("]]>", i + 9);
      if (e == std::string::npos) return err("unterminated CDATA");
      i = e + 3;
    } else if (text.compare(i, 2, "<?") == 0) {
      const auto e = text.find("?>", i + 2);
      if (e == std::string::npos) return err("unterminated processing instruction");
      i = e + 2;
    } else if (text.compare(i, 9, "<!DOCTYPE") == 0) {
      if (!stack.empty() || roots) return err("misplaced DOCTYPE");
      int depth = 0;
      for (++i; i < n; ++i) {
        if (text[i] == '[') ++depth;
        else if (text[i] == ']') --depth;
        else if (text[i] == '>' && depth == 0) break;
      }
      if (i >= n) return err("unterminated DOCTYPE");
      ++i;
    } else if (text.compare(i, 2, "</") == 0) {
      std::size_t k = i + 2;
      while (k < n && is_name(text[k])) ++k;
      const std::string name = text.substr(i + 2, k - i - 2);
      while (k < n && std::isspace(static_cast<unsigned char>(text[k]))) ++k;
      if (k >= n || text[k] != '>') return err("bad end tag");
      if (stack.empty() || stack.back() != name) return err("end tag </" + name + "> does not match");
      stack.pop_back();
      i = k + 1;
    } else {
      std::size_t k = i + 1;
      while (k < n && is_name(text[k])) ++k;
      const std::string name = text.substr(i + 1, k - i - 1);
      if (name.empty()) return err("bad start tag");
      std::vector<std::string> attrs;
      for (;;) {
        while (k < n && std::isspace(static_cast<unsigned char>(text[k]))) ++k;
        if (k >= n) return err("unterminated tag <" + name + ">");
        if (text[k] == '>' || text.compare(k, 2, "/>") == 0) break;
        const std::size_t a0 = k;
        while (k < n && is_name(text[k])) ++k;
        if (k == a0) return err("bad attribute in <" + name + ">");
        const std::string attr = text.substr(a0, k - a0);
        for (const auto& a : attrs) if (a == attr) return err("duplicate attribute " + attr);
        attrs.push_back(attr);
        while (k < n && std::isspace(static_cast<unsigned char>(text[k]))) ++k;
        if (k >= n || text[k] != '=') return err("attribute " + attr + " without value");
        ++k;
        while (k < n && std::isspace(static_cast<unsigned char>(text[k]))) ++k;
        if (k >= n || (text[k] != '"' && text[k] != '\'')) return err("unquoted attribute " + attr);
        const char q = text[k];
        for (++k; k < n && text[k] != q; ++k) {
          if (text[k] == '<') return err("'<' in attribute " + attr);
          if (text[k] == '&' && !check_entity(k)) return err("bad entity in attribute " + attr);
        }
        if (k >= n) return err("unterminated attribute " + attr);
        ++k;
      }
      if (stack.empty()) {
        if (roots++) return err("second root element <" + name + ">");
      }
      if (text[k] == '>') {
        stack.push_back(name);
        i = k + 1;
      } else {
        i = k + 2;
      }
    }
  }
  if (!stack.empty()) return "unclosed element <" + stack.back() + ">";
  if (roots != 1) return "no root element";
  return {};
}

}  // namespace quadlab::testing
