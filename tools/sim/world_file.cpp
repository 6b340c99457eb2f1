#include "tools/sim/world_file.hpp"

#include <toml++/toml.h>

#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

namespace terrastat::sim {
namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;

// Reads numbers from one table, remembering the first problem and refusing unknown keys.
class Fields {
 public:
  Fields(const toml::table& t, std::string path, std::string& err)
      : t_(t), path_(std::move(path)), err_(err) {}
  double num(const char* key, double fallback, bool required = false) {
    seen_.insert(key);
    const toml::node* n = t_.get(key);
    if (n == nullptr) {
      if (required) {
        fail(std::string(key) + " is required");
      }
      return fallback;
    }
    const auto v = n->value<double>();
    if (!v || !std::isfinite(*v)) {
      fail(std::string(key) + " must be a finite number");
      return fallback;
    }
    return *v;
  }
  std::string str(const char* key) {
    seen_.insert(key);
    const toml::node* n = t_.get(key);
    const auto v = n != nullptr ? n->value<std::string>() : std::nullopt;
    if (!v) {
      fail(std::string(key) + " must be a string");
      return {};
    }
    return *v;
  }
  void done() {
    for (const auto& [k, v] : t_) {
      if (seen_.count(std::string(k.str())) == 0) {
        fail("unknown key '" + std::string(k.str()) + "'");
      }
    }
  }
  void fail(const std::string& why) {
    if (err_.empty()) {
      err_ = path_ + ": " + why;
    }
  }
  void skip(const char* key) { seen_.insert(key); }

 private:
  const toml::table& t_;
  std::string path_;
  std::string& err_;
  std::set<std::string> seen_;
};

template <class F>
void each_table(const toml::table& parent, const char* key, const std::string& path,
                std::string& err, F&& f) {
  const toml::node* n = parent.get(key);
  if (n == nullptr) {
    return;
  }
  const toml::array* a = n->as_array();
  if (a == nullptr) {
    if (err.empty()) {
      err = path;
      err += '.';
      err += key;
      err += ": must be an array of tables";
    }
    return;
  }
  for (std::size_t i = 0; i < a->size(); ++i) {
    const toml::table* t = (*a)[i].as_table();
    std::string p = path;
    p += '.';
    p += key;
    p += '[';
    p += std::to_string(i);
    p += ']';
    if (t == nullptr) {
      if (err.empty()) {
        err = p;
        err += ": must be a table";
      }
      return;
    }
    Fields fl(*t, p, err);
    f(fl);
    fl.done();
  }
}

Ground read_ground(const toml::table& root, std::string& err) {
  Ground g;
  const toml::node* n = root.get("ground");
  if (n == nullptr) {
    return g;
  }
  const toml::table* t = n->as_table();
  if (t == nullptr) {
    err = "ground: must be a table";
    return g;
  }
  Fields f(*t, "ground", err);
  g.base = f.num("base", 0.0);
  g.slope_x = f.num("slope_x", 0.0);
  g.slope_y = f.num("slope_y", 0.0);
  g.rough_amplitude = f.num("rough_amplitude", 0.0);
  g.rough_wavelength = f.num("rough_wavelength", 2.0);
  g.rough_seed = static_cast<std::uint64_t>(f.num("rough_seed", 1.0));
  if (g.rough_amplitude < 0.0 || g.rough_wavelength <= 0.0) {
    f.fail("rough_amplitude must be >= 0 and rough_wavelength > 0");
  }
  f.skip("berm");
  f.skip("ramp");
  f.skip("ditch");
  f.done();
  each_table(*t, "berm", "ground", err, [&](Fields& b) {
    g.berms.push_back(Berm{b.num("x0", 0, true), b.num("y0", 0, true), b.num("x1", 0, true),
                           b.num("y1", 0, true), b.num("height", 0, true),
                           b.num("half_width", 1, true)});
    if (g.berms.back().half_width <= 0.0) {
      b.fail("half_width must be positive");
    }
  });
  each_table(*t, "ramp", "ground", err, [&](Fields& r) {
    g.ramps.push_back(Ramp{r.num("x0", 0, true), r.num("y0", 0, true), r.num("x1", 0, true),
                           r.num("y1", 0, true), r.num("grade", 0.0), r.num("cross", 0.0)});
  });
  each_table(*t, "ditch", "ground", err, [&](Fields& d) {
    g.ditches.push_back(Ditch{d.num("x0", 0, true), d.num("y0", 0, true), d.num("x1", 0, true),
                              d.num("y1", 0, true), d.num("depth", 0, true)});
    if (g.ditches.back().depth <= 0.0) {
      d.fail("depth must be positive");
    }
  });
  return g;
}

bool shape_of(const std::string& kind, Shape& s, bool& porous) {
  porous = false;
  if (kind == "box" || kind == "kerb" || kind == "wall" || kind == "building" ||
      kind == "vehicle" || kind == "sign") {
    s = Shape::kBox;
  } else if (kind == "hedge") {
    s = Shape::kBox;
    porous = true;
  } else if (kind == "pole" || kind == "trunk") {
    s = Shape::kCylinder;
  } else if (kind == "bush" || kind == "canopy") {
    s = Shape::kEllipsoid;
    porous = true;
  } else {
    return false;
  }
  return true;
}

}  // namespace

std::string parse_world(const std::string& text, World& out) {
  toml::table root;
  try {
    root = toml::parse(text);
  } catch (const toml::parse_error& e) {
    std::ostringstream m;
    m << "syntax error: " << e.description() << " (line " << e.source().begin.line << ")";
    return m.str();
  }
  std::string err;
  for (const auto& [k, v] : root) {
    if (k.str() != "ground" && k.str() != "object" && k.str() != "name") {
      return "unknown key '" + std::string(k.str()) + "'";
    }
  }
  Ground g = read_ground(root, err);
  std::vector<Object> objects;
  each_table(root, "object", "", err, [&](Fields& f) {
    Object ob;
    ob.kind = f.str("kind");
    bool porous = false;
    if (!shape_of(ob.kind, ob.shape, porous)) {
      f.fail("kind '" + ob.kind + "' is not a known object");
      return;
    }
    ob.cx = f.num("cx", 0, true);
    ob.cy = f.num("cy", 0, true);
    ob.yaw = f.num("yaw_deg", 0.0) * kDeg;
    ob.sx = f.num("sx", 0, true);
    ob.sy = f.num("sy", ob.sx);
    ob.z0 = f.num("z0", 0.0);
    ob.z1 = f.num("z1", 0, true);
    ob.density = f.num("density", porous ? 8.0 : 0.0);
    if (ob.sx <= 0.0 || ob.sy <= 0.0 || ob.z1 <= ob.z0 || ob.density < 0.0) {
      f.fail("sizes must be positive, z1 above z0 and density >= 0");
    }
    objects.push_back(ob);
  });
  if (!err.empty()) {
    return err;
  }
  out = World(std::move(g), std::move(objects));
  return {};
}

std::string load_world(const std::string& path, World& out) {
  std::ifstream in(path);
  if (!in) {
    return path + ": cannot be read";
  }
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string e = parse_world(ss.str(), out);
  return e.empty() ? e : path + ": " + e;
}

}  // namespace terrastat::sim
