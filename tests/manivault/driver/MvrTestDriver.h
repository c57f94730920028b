#pragma once
// The test driver of the `manivault` tests (never installed for users): a plugin that does
// nothing unless MVR_MV_TEST names a case; then, once Studio is up, it creates the datasets, opens
// "mvr Volume View", checks it and ends Studio with the case's result (0 = pass) — see
// tests/manivault/README.md. It talks to the view only through ManiVault (requestViewPlugin) and
// the view's invokable methods: the two plugins share no C++ type.
#include <ViewPlugin.h>

namespace mvr::mvtest {

class DriverView : public mv::plugin::ViewPlugin {
    Q_OBJECT
public:
    using ViewPlugin::ViewPlugin;
    void init() override {}
};

class MvrTestDriverFactory : public mv::plugin::ViewPluginFactory {
    Q_INTERFACES(mv::plugin::ViewPluginFactory mv::plugin::PluginFactory)
    Q_OBJECT
    Q_PLUGIN_METADATA(IID "nl.mvr.MvrTestDriver" FILE "MvrTestDriver.json")
public:
    void initialize() override;
    QIcon getIcon(const QColor& color = Qt::black) const override;
    mv::plugin::ViewPlugin* produce() override { return new DriverView(this); }
};

} // namespace mvr::mvtest
