#pragma once
// Conversions between the model's types and Qt's.
#include "core/Color.h"

#include <QColor>
#include <QString>

#include <string>

namespace mvr::ui {

inline QColor toQColor(const Rgba& c) { return QColor::fromRgbF(c.r, c.g, c.b, c.a); }
inline Rgba toRgba(const QColor& c) { return Rgba{float(c.redF()), float(c.greenF()), float(c.blueF()), float(c.alphaF())}; }
// The same colour fully opaque (for outlines and headers, where a 5 % alpha would be invisible).
inline QColor opaque(const Rgba& c) { return QColor::fromRgbF(c.r, c.g, c.b, 1.f); }
inline QString qstr(const std::string& s) { return QString::fromStdString(s); }

} // namespace mvr::ui
