#include "io/media.hpp"

#include <dlfcn.h>
#include <unistd.h>

#include <climits>
#include <mutex>

#include "io/io.hpp"

namespace binofeat {
namespace {

std::string program_folder() {
    char path[PATH_MAX];
    const ssize_t n = readlink("/proc/self/exe", path, sizeof path - 1);
    if (n <= 0) return {};
    const std::string exe(path, static_cast<std::size_t>(n));
    const auto slash = exe.rfind('/');
    return slash == std::string::npos ? std::string{} : exe.substr(0, slash);
}

const Media* load() {
    std::string error;
    void* handle = nullptr;
    const std::string folder = program_folder();
    if (!folder.empty()) {
        handle = dlopen((folder + "/" + kMediaLibrary).c_str(), RTLD_NOW | RTLD_LOCAL);
        if (handle == nullptr) error = dlerror();
    }
    if (handle == nullptr) handle = dlopen(kMediaLibrary, RTLD_NOW | RTLD_LOCAL);
    if (handle == nullptr) {
        const char* e = dlerror();
        throw InputError(std::string("cannot load the image and video plugin ") + kMediaLibrary +
                         ": " + (error.empty() && e != nullptr ? e : error));
    }
    const auto entry = reinterpret_cast<MediaEntry>(dlsym(handle, kMediaEntry));
    if (entry == nullptr) {
        throw InputError(std::string("the image and video plugin ") + kMediaLibrary +
                         " has no entry point " + kMediaEntry);
    }
    return entry();
}

}  // namespace

const Media& media() {
    static std::once_flag once;
    static const Media* instance = nullptr;
    std::call_once(once, [] { instance = load(); });
    return *instance;
}

}  // namespace binofeat
