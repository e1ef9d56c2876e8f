# VTK widget tests (filled by the widgets work)
