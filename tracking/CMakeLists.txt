# tracking: 6-DOF prop sources, filters and calibration (no VTK). Its sources arrive with the
# tracking issue; until then the module builds nothing.
