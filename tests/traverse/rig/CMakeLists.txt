# tests of traverse/src/rig
