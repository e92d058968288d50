# tests of traverse/src/vxm
