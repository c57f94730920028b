// Runs the QTest classes registered with MVR_UI_TEST: `test [ClassName] [QTest options]`.
#include "UiTestUtil.h"

#include <QApplication>
#include <QSettings>
#include <QTemporaryDir>
#include <QStyleFactory>
#include <QTest>

#include <cstdio>
#include <memory>

#ifdef MVR_UI_GL_TESTS
#include "ui/VolumeViewWidget.h"
#endif

int main(int argc, char** argv) {
#ifdef MVR_UI_GL_TESTS
    mvr::ui::VolumeViewWidget::setDefaultSurfaceFormat();
#endif
    QApplication app(argc, argv);
    // Never the user's settings: mvr-studio's layout and recent files go to a folder of this run.
    QTemporaryDir settingsDir;
    if (!settingsDir.isValid()) {
        std::fprintf(stderr, "cannot create a temporary settings folder\n");
        return 2;
    }
    QSettings::setDefaultFormat(QSettings::IniFormat);
    QSettings::setPath(QSettings::IniFormat, QSettings::UserScope, settingsDir.path());
    QSettings::setPath(QSettings::NativeFormat, QSettings::UserScope, settingsDir.path());
    QApplication::setOrganizationName(QStringLiteral("mvr-test"));
    QApplication::setApplicationName(QStringLiteral("mvr-studio-test"));
    QApplication::setStyle(QStyleFactory::create(QStringLiteral("Fusion")));
    QString only;
    QStringList args{QString::fromLocal8Bit(argv[0])};
    for (int i = 1; i < argc; ++i) {
        const QString a = QString::fromLocal8Bit(argv[i]);
        if (i == 1 && !a.startsWith(QLatin1Char('-')) && a.endsWith(QLatin1String("Test")))
            only = a;
        else
            args << a;
    }
    int status = 0, ran = 0;
    for (const auto& make : mvr::uitest::TestRegistry::factories()) {
        std::unique_ptr<QObject> t(make());
        if (!only.isEmpty() && only != QLatin1String(t->metaObject()->className())) continue;
        ++ran;
        status |= QTest::qExec(t.get(), args);
    }
    if (ran == 0) {
        std::fprintf(stderr, "no test class named %s\n", qPrintable(only));
        return 2;
    }
    return status;
}
