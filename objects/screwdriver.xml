<!--
  A flat-blade screwdriver, lying on its handle with the shaft pointing along +x.

  The body origin (the object position the policy sees) is the centre of the handle, where it is
  grasped. Sizes and materials of a common 5.5 mm x 125 mm screwdriver:
    handle  capsule, radius 17.5 mm, 115 mm long end to end, polypropylene (900 kg/m3): ~90 g
    shaft   cylinder, radius 3 mm, 120 mm long, steel (7850 kg/m3): ~27 g
    blade   flat tip 8 x 6 x 1 mm, steel
  The centre of mass (~27 mm along the shaft from the handle centre) lies over the handle's contact
  line, so it rests on the handle alone with the shaft held clear of the table, as a real one does.
  A capsule rather than a cylinder: MuJoCo's capsule-box collider gives two contacts along the
  handle, so it lies still; a cylinder on its side gets one general-convex contact and rocks.
  Collision geoms only (group 0): robosuite's MujocoXMLObject duplicates them as visual geoms.
-->
<mujoco model="screwdriver">
  <worldbody>
    <body>
      <body name="object">
        <geom name="handle" type="capsule" fromto="-0.04 0 0 0.04 0 0" size="0.0175"
              density="900" friction="1.0 0.005 0.0001" rgba="0.85 0.15 0.1 1" group="0"/>
        <geom name="shaft" type="cylinder" fromto="0.0575 0 0 0.1775 0 0" size="0.003"
              density="7850" rgba="0.7 0.7 0.72 1" group="0"/>
        <geom name="blade" type="box" pos="0.1815 0 0" size="0.004 0.003 0.0005"
              density="7850" rgba="0.7 0.7 0.72 1" group="0"/>
      </body>
      <site name="bottom_site" pos="0 0 -0.0175" size="0.005" rgba="0 0 0 0"/>
      <site name="top_site" pos="0 0 0.0175" size="0.005" rgba="0 0 0 0"/>
      <site name="horizontal_radius_site" pos="0.1855 0 0" size="0.005" rgba="0 0 0 0"/>
    </body>
  </worldbody>
</mujoco>
