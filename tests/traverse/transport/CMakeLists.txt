# tests of traverse/src/transport
