// QCustomPlot 2.1 (Debian's libqcustomplot-dev, Qt 6 build) for a project built with
// QT_NO_KEYWORDS: its header still says `signals`, `slots`, `emit` and `foreach`, so they are
// defined for this one include and removed again. Include this instead of <qcustomplot.h>.
#pragma once

#include <QtGlobal>

#ifdef QT_NO_KEYWORDS
#define signals Q_SIGNALS
#define slots Q_SLOTS
#define emit Q_EMIT
#define foreach Q_FOREACH
#include <qcustomplot.h>
#undef signals
#undef slots
#undef emit
#undef foreach
#else
#include <qcustomplot.h>
#endif
