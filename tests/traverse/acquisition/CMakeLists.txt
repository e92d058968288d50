# tests of traverse/src/acquisition
