#include "render/colormap.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <stdexcept>

#include "sim/model/params.hpp"

namespace magbeads::render {
namespace {

struct Entry {
  int index;  // position in the original 256-entry table
  float r, g, b;
};

// matplotlib's _viridis_data (lib/matplotlib/_cm_listed.py), every 8th entry and the last.
constexpr Entry viridis[] = {
    {0, 0.267004f, 0.004874f, 0.329415f},   {8, 0.277018f, 0.050344f, 0.375715f},
    {16, 0.282327f, 0.094955f, 0.417331f},  {24, 0.282884f, 0.135920f, 0.453427f},
    {32, 0.278826f, 0.175490f, 0.483397f},  {40, 0.270595f, 0.214069f, 0.507052f},
    {48, 0.258965f, 0.251537f, 0.524736f},  {56, 0.244972f, 0.287675f, 0.537260f},
    {64, 0.229739f, 0.322361f, 0.545706f},  {72, 0.214298f, 0.355619f, 0.551184f},
    {80, 0.199430f, 0.387607f, 0.554642f},  {88, 0.185556f, 0.418570f, 0.556753f},
    {96, 0.172719f, 0.448791f, 0.557885f},  {104, 0.160665f, 0.478540f, 0.558115f},
    {112, 0.149039f, 0.508051f, 0.557250f}, {120, 0.137770f, 0.537492f, 0.554906f},
    {128, 0.127568f, 0.566949f, 0.550556f}, {136, 0.120565f, 0.596422f, 0.543611f},
    {144, 0.120638f, 0.625828f, 0.533488f}, {152, 0.132268f, 0.655014f, 0.519661f},
    {160, 0.157851f, 0.683765f, 0.501686f}, {168, 0.196571f, 0.711827f, 0.479221f},
    {176, 0.246070f, 0.738910f, 0.452024f}, {184, 0.304148f, 0.764704f, 0.419943f},
    {192, 0.369214f, 0.788888f, 0.382914f}, {200, 0.440137f, 0.811138f, 0.340967f},
    {208, 0.515992f, 0.831158f, 0.294279f}, {216, 0.595839f, 0.848717f, 0.243329f},
    {224, 0.678489f, 0.863742f, 0.189503f}, {232, 0.762373f, 0.876424f, 0.137064f},
    {240, 0.845561f, 0.887322f, 0.099702f}, {248, 0.926106f, 0.897330f, 0.104071f},
    {255, 0.993248f, 0.906157f, 0.143936f},
};

// matplotlib's _magma_data, every 8th entry and the last.
constexpr Entry magma[] = {
    {0, 0.001462f, 0.000466f, 0.013866f},   {8, 0.013708f, 0.011771f, 0.068667f},
    {16, 0.039608f, 0.031090f, 0.133515f},  {24, 0.074257f, 0.052017f, 0.202660f},
    {32, 0.113094f, 0.065492f, 0.276784f},  {40, 0.159018f, 0.068354f, 0.352688f},
    {48, 0.211718f, 0.061992f, 0.418647f},  {56, 0.265447f, 0.060237f, 0.461840f},
    {64, 0.316654f, 0.071690f, 0.485380f},  {72, 0.366012f, 0.090314f, 0.497960f},
    {80, 0.414709f, 0.110431f, 0.504662f},  {88, 0.463508f, 0.129893f, 0.507652f},
    {96, 0.512831f, 0.148179f, 0.507648f},  {104, 0.562866f, 0.165368f, 0.504692f},
    {112, 0.613617f, 0.181811f, 0.498536f}, {120, 0.664915f, 0.198075f, 0.488836f},
    {128, 0.716387f, 0.214982f, 0.475290f}, {136, 0.767398f, 0.233705f, 0.457755f},
    {144, 0.816914f, 0.255895f, 0.436461f}, {152, 0.863320f, 0.283729f, 0.412403f},
    {160, 0.904281f, 0.319610f, 0.388137f}, {168, 0.937221f, 0.364929f, 0.368567f},
    {176, 0.960949f, 0.418323f, 0.359630f}, {184, 0.976690f, 0.476226f, 0.364466f},
    {192, 0.986700f, 0.535582f, 0.382210f}, {200, 0.992785f, 0.594891f, 0.410283f},
    {208, 0.996096f, 0.653659f, 0.446213f}, {216, 0.997325f, 0.711848f, 0.488154f},
    {224, 0.996898f, 0.769591f, 0.534892f}, {232, 0.995131f, 0.827052f, 0.585701f},
    {240, 0.992440f, 0.884330f, 0.640099f}, {248, 0.989434f, 0.941470f, 0.697519f},
    {255, 0.987053f, 0.991438f, 0.749504f},
};

constexpr Entry gray[] = {{0, 0.0f, 0.0f, 0.0f}, {255, 1.0f, 1.0f, 1.0f}};

template <std::size_t N>
glm::vec3 lookup(const Entry (&table)[N], float t) {
  const float x = std::clamp(t, 0.0f, 1.0f) * 255.0f;
  std::size_t i = 0;
  while (i + 2 < N && static_cast<float>(table[i + 1].index) < x) ++i;
  const Entry& a = table[i];
  const Entry& b = table[i + 1];
  const float f = std::clamp((x - static_cast<float>(a.index)) / static_cast<float>(b.index - a.index), 0.0f, 1.0f);
  return glm::mix(glm::vec3(a.r, a.g, a.b), glm::vec3(b.r, b.g, b.b), f);
}

// Tableau 10.
constexpr std::array<std::uint32_t, 10> tableau10 = {0x4e79a7, 0xf28e2b, 0xe15759, 0x76b7b2, 0x59a14f,
                                                     0xedc948, 0xb07aa1, 0xff9da7, 0x9c755f, 0xbab0ac};

// 0xRRGGBBAA as a colour.
glm::vec4 rgba(std::uint32_t v) {
  return {static_cast<float>((v >> 24) & 255) / 255.0f, static_cast<float>((v >> 16) & 255) / 255.0f,
          static_cast<float>((v >> 8) & 255) / 255.0f, static_cast<float>(v & 255) / 255.0f};
}

glm::vec3 hex_rgb(std::uint32_t v) {
  return {static_cast<float>((v >> 16) & 255) / 255.0f, static_cast<float>((v >> 8) & 255) / 255.0f,
          static_cast<float>(v & 255) / 255.0f};
}

}  // namespace

const std::vector<std::string>& colormap_names() { return sim::colormap_names(); }

bool has_colormap(const std::string& name) {
  const auto& n = colormap_names();
  return std::find(n.begin(), n.end(), name) != n.end();
}

glm::vec3 colormap(const std::string& name, float t) {
  if (name == "viridis") return lookup(viridis, t);
  if (name == "magma") return lookup(magma, t);
  if (name == "gray" || name == "grey") return lookup(gray, t);
  throw std::invalid_argument("unknown colour map '" + name + "' (viridis, magma, gray)");
}

glm::vec3 categorical_color(std::int64_t id) {
  // splitmix64 finaliser: a cheap, well-mixed hash of the id.
  std::uint64_t z = static_cast<std::uint64_t>(id) + 0x9e3779b97f4a7c15ULL;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  z ^= z >> 31;
  return hex_rgb(tableau10[z % tableau10.size()]);
}

glm::vec4 parse_color(const std::string& text) {
  std::string s;
  for (char c : text)
    if (!std::isspace(static_cast<unsigned char>(c)))
      s += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  for (const sim::NamedColor& n : sim::kColorNames)
    if (s == n.name) return rgba(n.rgba);
  auto bad = [&] { return std::invalid_argument("bad colour '" + text + "' (use #rrggbb, #rrggbbaa or a name)"); };
  if (s.empty() || s[0] != '#') throw bad();
  std::string hex = s.substr(1);
  for (char c : hex)
    if (!std::isxdigit(static_cast<unsigned char>(c))) throw bad();
  if (hex.size() == 3) hex = std::string{hex[0], hex[0], hex[1], hex[1], hex[2], hex[2]};
  if (hex.size() == 6) hex += "ff";
  if (hex.size() != 8) throw bad();
  return rgba(static_cast<std::uint32_t>(std::stoul(hex, nullptr, 16)));
}

}  // namespace magbeads::render
