#pragma once
// GDAL's drivers registered once per process, errors routed to exceptions (private to terrain/).
#include <mutex>
#include <string>

#include <cpl_error.h>
#include <gdal.h>

namespace debrisflow {

inline void ensure_gdal() {
    static std::once_flag once;
    std::call_once(once, [] {
        GDALAllRegister();
        CPLSetErrorHandler(CPLQuietErrorHandler);  // errors are reported through exceptions
    });
}

/// " (GDAL: <its last error>)", or "" when it has none: appended to the messages.
inline std::string last_gdal_error() {
    const char* m = CPLGetLastErrorMsg();
    return m && *m ? std::string(" (GDAL: ") + m + ")" : std::string();
}

}  // namespace debrisflow
