# tests of traverse/src/grbl
