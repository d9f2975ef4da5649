#pragma once
/// What a plugin author includes to export a plugin:
///
///   const mbobs::PluginDescriptor* describe() {
///     static const mbobs::PluginDescriptor d{mbobs::kPluginAbiVersion, mbobs::PluginKind::filter,
///         "myKF", "1.0.0", "My Kalman filter", nullptr, nullptr, &createMyKF};
///     return &d;
///   }
///   MBOBS_EXPORT_PLUGIN(describe)
///
/// Exactly one MBOBS_EXPORT_PLUGIN per shared library.
#include <boost/dll/alias.hpp>

#include "mbobs/plugin.hpp"

#define MBOBS_EXPORT_PLUGIN(describeFunction) BOOST_DLL_ALIAS(describeFunction, mbobs_plugin)
