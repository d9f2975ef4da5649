#include "mbobs/registry.hpp"

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <list>
#include <mutex>
#include <set>
#include <string_view>

#include <dlfcn.h>
#include <link.h>

#include <boost/dll/runtime_symbol_info.hpp>
#include <boost/dll/shared_library.hpp>
#include <nlohmann/json.hpp>

#include "mbobs/json_reader.hpp"
#include "plugin_guards.hpp"

#ifndef MBOBS_BUILD_PLUGIN_DIR
#error "MBOBS_BUILD_PLUGIN_DIR must be defined by the build (core/CMakeLists.txt)"
#endif
#ifndef MBOBS_INSTALL_PLUGIN_DIR
#error "MBOBS_INSTALL_PLUGIN_DIR must be defined by the build (core/CMakeLists.txt)"
#endif

namespace mbobs {
namespace {

namespace fs = std::filesystem;

/// Whether the entry point `symbol` of `library` is what MBOBS_EXPORT_PLUGIN exports: the
/// Boost.DLL alias, a data object holding a pointer to code of the same library. A plain
/// function of that name would otherwise be read as a pointer and its first bytes jumped to.
/// Returns "" if it is, else what it is instead.
std::string entryPointProblem(void* library, const char* symbol) {
  void* address = ::dlsym(library, symbol);
  Dl_info info{};
  void* symbolEntry = nullptr;
  if (address == nullptr || ::dladdr1(address, &info, &symbolEntry, RTLD_DL_SYMENT) == 0 || symbolEntry == nullptr)
    return "a symbol the loader cannot describe";
  const auto* entry = static_cast<const ElfW(Sym)*>(symbolEntry);
  const int type = ELF64_ST_TYPE(entry->st_info);
  if (type == STT_FUNC || type == STT_GNU_IFUNC) return "a function, not the alias MBOBS_EXPORT_PLUGIN defines";
  if (type != STT_OBJECT || entry->st_size < sizeof(void*)) return "not a pointer to the entry function";
  void* target = nullptr;
  std::memcpy(&target, address, sizeof target);
  Dl_info targetInfo{};
  if (target == nullptr || ::dladdr(target, &targetInfo) == 0 || targetInfo.dli_fbase != info.dli_fbase)
    return "a pointer that does not lead to code of the same library";
  return "";
}

/// Absolute, lexically normal, without a trailing separator.
std::string normalFolder(const std::string& folder) {
  std::error_code ec;
  fs::path p = fs::absolute(fs::path(folder), ec);
  if (ec) p = fs::path(folder);
  p = p.lexically_normal();
  if (!p.has_filename() && p.has_parent_path() && p != p.root_path()) p = p.parent_path();
  return p.string();
}

/// The file's identity: its canonical path if it exists, else its absolute normal path.
std::string canonicalFile(const std::string& file) {
  std::error_code ec;
  const fs::path canonical = fs::canonical(fs::path(file), ec);
  if (!ec) return canonical.string();
  return normalFolder(file);
}

std::string join(const std::vector<std::string>& items, const char* separator = ", ") {
  std::string out;
  for (const auto& item : items) out += (out.empty() ? "" : separator) + item;
  return out;
}

/// Boost.DLL puts the dlerror() text inside "(dlerror system message: ...)"; keep only it.
std::string dlerrorText(const std::string& what) {
  static constexpr std::string_view marker = "(dlerror system message: ";
  const auto begin = what.find(marker);
  if (begin == std::string::npos) return what;
  const auto textBegin = begin + marker.size();
  const auto end = what.rfind(')');
  if (end == std::string::npos || end <= textBegin) return what.substr(textBegin);
  return what.substr(textBegin, end - textBegin);
}

/// The folder holding the running core library (libmbobs.so), canonical; "" if unknown.
std::string coreLibraryFolder() {
  static const int anchor = 0;  // an object inside this library
  boost::dll::fs::error_code ec;
  const auto location = boost::dll::symbol_location_ptr(&anchor, ec);
  if (ec) return {};
  std::error_code fsEc;
  const auto folder = fs::canonical(fs::path(location.string()).parent_path(), fsEc);
  return fsEc ? std::string() : folder.string();
}

/// Whether a compiled-in plugin folder, <libdir>/mbobs/plugins, belongs to the same tree as
/// the running core library (which lives in <libdir>). Plugins of another tree were built
/// against another copy of the core and must not be mixed with this one.
bool belongsToCore(const std::string& pluginFolder, const std::string& coreFolder) {
  if (coreFolder.empty()) return true;
  const fs::path libdir = fs::path(pluginFolder).lexically_normal().parent_path().parent_path();
  std::error_code ec;
  const auto canonical = fs::weakly_canonical(libdir, ec);
  return !ec && canonical == fs::path(coreFolder);
}

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

struct Entry {
  PluginInfo info;
  const PluginDescriptor* descriptor = nullptr;  ///< static storage of the (never unloaded) library
};

}  // namespace

struct PluginRegistry::Impl {
  std::recursive_mutex mutex;
  std::vector<std::string> addedFolders;  ///< front = searched first
  /// Every library ever opened, plugin or not; never unloaded (see registry.hpp).
  std::list<boost::dll::shared_library> libraries;
  std::set<std::string> attempted;  ///< canonical paths discover() has tried
  std::vector<Entry> entries;       ///< in load order
  std::vector<std::string> problems;
  bool discovered = false;

  std::vector<std::string> searchPaths() const;
  const Entry& loadFile(const std::string& file);
  void discover();
  void ensureDiscovered() {
    if (!discovered) discover();
  }
  const Entry& find(PluginKind kind, const std::string& name);
};

std::vector<std::string> PluginRegistry::Impl::searchPaths() const {
  std::vector<std::string> folders = addedFolders;
  if (const char* env = std::getenv("MBOBS_PLUGIN_PATH")) {
    std::string_view rest(env);
    while (!rest.empty()) {
      const auto colon = rest.find(':');
      const std::string item(rest.substr(0, colon));
      if (!item.empty()) folders.push_back(item);
      if (colon == std::string_view::npos) break;
      rest.remove_prefix(colon + 1);
    }
  }
  boost::dll::fs::error_code ec;
  const auto program = boost::dll::program_location(ec);
  if (!ec) folders.push_back((program.parent_path() / ".." / "lib" / "mbobs" / "plugins").string());
  const auto core = coreLibraryFolder();
  if (belongsToCore(MBOBS_INSTALL_PLUGIN_DIR, core)) folders.push_back(MBOBS_INSTALL_PLUGIN_DIR);
  if (belongsToCore(MBOBS_BUILD_PLUGIN_DIR, core)) folders.push_back(MBOBS_BUILD_PLUGIN_DIR);

  std::vector<std::string> unique;
  for (const auto& folder : folders) {
    const auto normal = normalFolder(folder);
    if (std::find(unique.begin(), unique.end(), normal) == unique.end()) unique.push_back(normal);
  }
  return unique;
}

namespace {

/// The descriptor a loaded library's entry point returns, checked (ABI first, then kind and
/// name); PluginError naming `file` otherwise.
const PluginDescriptor& checkedDescriptor(const boost::dll::shared_library& library, const std::string& file) {
  if (!library.has(kPluginEntryPointName))
    throw PluginError("'" + file + "' is not an mbobs plugin: it has no '" +
                      std::string(kPluginEntryPointName) +
                      "' entry point (plugins export one with MBOBS_EXPORT_PLUGIN)");

  const std::string problem = entryPointProblem(library.native(), kPluginEntryPointName);
  if (!problem.empty())
    throw PluginError("'" + file + "' is not an mbobs plugin: its '" + std::string(kPluginEntryPointName) + "' is " +
                      problem + " (plugins export it with MBOBS_EXPORT_PLUGIN)");

  const PluginDescriptor* descriptor = nullptr;
  try {
    auto& entryPoint = library.get_alias<PluginEntryPoint>(kPluginEntryPointName);
    descriptor = entryPoint();
  } catch (const std::exception& e) {
    throw PluginError("plugin library '" + file + "': its entry point threw: " + e.what());
  } catch (...) {
    throw PluginError("plugin library '" + file + "': its entry point threw an unknown exception");
  }
  if (descriptor == nullptr)
    throw PluginError("plugin library '" + file + "': its entry point returned no descriptor");

  // abiVersion first: with another version, no other member can be trusted.
  const int abi = descriptor->abiVersion;
  if (abi != kPluginAbiVersion)
    throw PluginError("plugin library '" + file + "' was built for plugin ABI " +
                      std::to_string(abi) + ", this mbobs uses ABI " +
                      std::to_string(kPluginAbiVersion) + "; rebuild it against this mbobs");

  const auto kindValue = static_cast<int>(descriptor->kind);
  if (kindValue < static_cast<int>(PluginKind::model) ||
      kindValue > static_cast<int>(PluginKind::filter))
    throw PluginError("plugin library '" + file + "': unknown plugin kind " +
                      std::to_string(kindValue));
  if (descriptor->name == nullptr || *descriptor->name == '\0')
    throw PluginError("plugin library '" + file + "': its descriptor has no name");
  return *descriptor;
}

/// The registry's entry for `descriptor` from `file`, its parameter table and factory checked.
Entry entryFor(const PluginDescriptor* descriptor, const std::string& file) {
  Entry entry;
  entry.descriptor = descriptor;
  entry.info.kind = descriptor->kind;
  entry.info.name = descriptor->name;
  entry.info.version = descriptor->version ? descriptor->version : "";
  entry.info.description = descriptor->description ? descriptor->description : "";
  entry.info.file = file;
  entry.info.parameters = descriptor->parameters;
  if (descriptor->parameters.count < 0 || (descriptor->parameters.count > 0 && descriptor->parameters.items == nullptr))
    throw PluginError("plugin '" + entry.info.name + "' in '" + file + "': its parameter table is malformed");
  entry.info.defaultsPerModel = descriptor->defaultsPerModel;

  const bool hasFactory = (entry.info.kind == PluginKind::model && descriptor->createModel) ||
                          (entry.info.kind == PluginKind::sensor && descriptor->createSensor) ||
                          (entry.info.kind == PluginKind::filter && descriptor->createFilter);
  if (!hasFactory)
    throw PluginError("plugin '" + entry.info.name + "' in '" + file + "' is a " +
                      toString(entry.info.kind) + " plugin without a " +
                      toString(entry.info.kind) + " factory");
  return entry;
}

}  // namespace

const Entry& PluginRegistry::Impl::loadFile(const std::string& requested) {
  const std::string file = canonicalFile(requested);
  for (const auto& entry : entries)
    if (entry.info.file == file) return entry;

  std::error_code ec;
  if (!fs::is_regular_file(fs::path(file), ec))
    throw PluginError("plugin library '" + file + "' does not exist or is not a file");

  boost::dll::shared_library loaded;
  try {
    loaded.load(boost::dll::fs::path(file),
                boost::dll::load_mode::rtld_now | boost::dll::load_mode::rtld_local);
  } catch (const std::exception& e) {
    throw PluginError("cannot load plugin library '" + file + "': " + dlerrorText(e.what()));
  }
  // Keep it loaded whatever happens next: its static initializers have run.
  libraries.push_back(std::move(loaded));
  const auto& library = libraries.back();

  Entry entry = entryFor(&checkedDescriptor(library, file), file);
  for (const auto& other : entries)
    if (other.info.kind == entry.info.kind && other.info.name == entry.info.name)
      throw PluginError("'" + file + "' provides " + toString(entry.info.kind) + " plugin '" +
                        entry.info.name + "', already loaded from '" + other.info.file +
                        "'; the first one in the search path wins, this one is ignored");

  entries.push_back(std::move(entry));
  return entries.back();
}

void PluginRegistry::Impl::discover() {
  for (const auto& folder : searchPaths()) {
    std::error_code ec;
    if (!fs::is_directory(fs::path(folder), ec)) continue;  // a missing folder is harmless
    std::vector<std::string> files;
    fs::directory_iterator it(fs::path(folder), ec), end;
    if (ec) {
      problems.push_back("cannot read plugin folder '" + folder + "': " + ec.message());
      continue;
    }
    for (; it != end; it.increment(ec)) {
      if (ec) {
        problems.push_back("cannot read plugin folder '" + folder + "': " + ec.message());
        break;
      }
      const auto& path = it->path();
      const std::string filename = path.filename().string();
      if (filename.size() <= 3 || filename.compare(filename.size() - 3, 3, ".so") != 0) continue;
      std::error_code fileEc;
      if (!fs::is_regular_file(path, fileEc)) continue;
      files.push_back(path.string());
    }
    std::sort(files.begin(), files.end());
    for (const auto& file : files) {
      const auto canonical = canonicalFile(file);
      if (!attempted.insert(canonical).second) continue;
      try {
        loadFile(canonical);
      } catch (const std::exception& e) {
        problems.push_back(e.what());
      }
    }
  }
  discovered = true;
}

const Entry& PluginRegistry::Impl::find(PluginKind kind, const std::string& name) {
  ensureDiscovered();
  std::vector<std::string> names;
  const Entry* otherKind = nullptr;
  for (const auto& entry : entries) {
    if (entry.info.kind == kind) {
      if (entry.info.name == name) return entry;
      names.push_back(entry.info.name);
    } else if (entry.info.name == name) {
      otherKind = &entry;
    }
  }
  std::sort(names.begin(), names.end());
  std::string message = "no " + std::string(toString(kind)) + " plugin named '" + name + "';";
  if (otherKind != nullptr) {
    message += " '" + name + "' is a " + toString(otherKind->info.kind) + " plugin;";
  } else {
    std::string suggestion;
    for (const auto& candidate : names)
      if (lower(candidate) == lower(name)) suggestion = candidate;
    if (suggestion.empty()) suggestion = JsonReader::nearest(name, names);
    if (!suggestion.empty()) message += " did you mean '" + suggestion + "'?";
  }
  message += " available: " + (names.empty() ? std::string("(none)") : join(names));
  message += " (searched: " + join(searchPaths()) + ")";
  if (!problems.empty())
    message += "; " + std::to_string(problems.size()) +
               " librar" + (problems.size() == 1 ? "y was" : "ies were") +
               " skipped, `mbobs plugins` says why";
  throw PluginError(message);
}

PluginRegistry& PluginRegistry::instance() {
  // Leaked on purpose: the libraries must outlive every object they created, including
  // objects destroyed by other static destructors at exit.
  static PluginRegistry* registry = new PluginRegistry();
  return *registry;
}

PluginRegistry::PluginRegistry() : impl_(std::make_unique<Impl>()) {}
PluginRegistry::~PluginRegistry() = default;

void PluginRegistry::addSearchPath(const std::string& folder) {
  std::lock_guard lock(impl_->mutex);
  impl_->addedFolders.insert(impl_->addedFolders.begin(), normalFolder(folder));
  impl_->discovered = false;  // the next lookup also looks in the new folder
}

std::vector<std::string> PluginRegistry::searchPaths() const {
  std::lock_guard lock(impl_->mutex);
  return impl_->searchPaths();
}

void PluginRegistry::discover() {
  std::lock_guard lock(impl_->mutex);
  impl_->discover();
}

PluginInfo PluginRegistry::load(const std::string& file) {
  std::lock_guard lock(impl_->mutex);
  return impl_->loadFile(file).info;
}

std::vector<PluginInfo> PluginRegistry::plugins() {
  std::lock_guard lock(impl_->mutex);
  impl_->ensureDiscovered();
  std::vector<PluginInfo> out;
  for (const auto& entry : impl_->entries) out.push_back(entry.info);
  std::sort(out.begin(), out.end(), [](const PluginInfo& a, const PluginInfo& b) {
    if (a.kind != b.kind) return static_cast<int>(a.kind) < static_cast<int>(b.kind);
    return a.name < b.name;
  });
  return out;
}

std::vector<std::string> PluginRegistry::problems() {
  std::lock_guard lock(impl_->mutex);
  impl_->ensureDiscovered();
  return impl_->problems;
}

std::unique_ptr<Model> PluginRegistry::createModel(const std::string& name,
                                                   const nlohmann::json& parameters) {
  ModelFactory factory = nullptr;
  {
    std::lock_guard lock(impl_->mutex);
    factory = impl_->find(PluginKind::model, name).descriptor->createModel;
  }
  auto model = detail::callPlugin(name, "", [&] { return factory(parameters); });
  if (!model) throw PluginError("plugin '" + name + "': its factory returned no model");
  return detail::guardModel(std::move(model), name);
}

std::unique_ptr<Sensor> PluginRegistry::createSensor(const std::string& name, const Model& model,
                                                     const nlohmann::json& parameters) {
  SensorFactory factory = nullptr;
  {
    std::lock_guard lock(impl_->mutex);
    factory = impl_->find(PluginKind::sensor, name).descriptor->createSensor;
  }
  auto sensor = detail::callPlugin(name, "", [&] { return factory(model, parameters); });
  if (!sensor) throw PluginError("plugin '" + name + "': its factory returned no sensor");
  return detail::guardSensor(std::move(sensor), name);
}

std::unique_ptr<Filter> PluginRegistry::createFilter(const std::string& name) {
  FilterFactory factory = nullptr;
  {
    std::lock_guard lock(impl_->mutex);
    factory = impl_->find(PluginKind::filter, name).descriptor->createFilter;
  }
  auto filter = detail::callPlugin(name, "", [&] { return factory(); });
  if (!filter) throw PluginError("plugin '" + name + "': its factory returned no filter");
  return detail::guardFilter(std::move(filter), name);
}

}  // namespace mbobs
