// The static files hx bridge serves over plain HTTP on its WebSocket port
// (docs/bridge.md, "Web page"): GET / is DIR/index.html, GET /a/b.js is
// DIR/a/b.js; anything outside DIR, hidden or not a regular file is 404.
#pragma once

#include <optional>
#include <string>

namespace hx::bridge {

/// The file under `root` that `resource` (the request target, e.g.
/// "/app.js?v=2") names, or nullopt: no "..", no hidden parts ("/.git"),
/// no NUL or backslash, percent-escapes decoded first. "/" and "/dir/" name
/// their index.html. Existence is not checked here.
std::optional<std::string> resolve_static_path(const std::string& root, const std::string& resource);

/// The Content-Type of a file by its extension ("application/octet-stream"
/// for unknown ones).
std::string content_type_of(const std::string& path);

/// The default web root: $HX_WEB_ROOT, else `share_dir`/web when it exists
/// (hx::share_directory(): the installed page, or in the build tree a link to
/// the source's web/), else "" (no page).
std::string default_web_root(const std::string& share_dir);

}  // namespace hx::bridge
