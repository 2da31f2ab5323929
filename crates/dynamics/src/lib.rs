//! Vehicle models shared by the simulator and the controllers: IDM, kinematic bicycle, footprints.
