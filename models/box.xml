<?xml version="1.0"?>
<!-- vsgrasp object tracker configuration (ViSP vpMbGenericTracker, edges + KLT)
     for the 0.043 x 0.043 x 0.141 m textured box of models/box.cao, seen at
     0.3 to 1.5 m by Pepper's bottom camera at 640x480. The camera itself comes
     from CAMERA_BOTTOM_INFO (or - -camera), not from this file. -->
<conf>
  <ecm>
    <mask>
      <size>5</size>
      <nb_mask>180</nb_mask>
    </mask>
    <range>
      <tracking>16</tracking>
    </range>
    <contrast>
      <edge_threshold>7000</edge_threshold>
      <mu1>0.5</mu1>
      <mu2>0.5</mu2>
    </contrast>
    <sample>
      <step>3</step>
    </sample>
  </ecm>
  <klt>
    <mask_border>3</mask_border>
    <max_features>300</max_features>
    <window_size>5</window_size>
    <quality>0.01</quality>
    <min_distance>4</min_distance>
    <harris>0.01</harris>
    <size_block>3</size_block>
    <pyramid_lvl>3</pyramid_lvl>
  </klt>
  <face>
    <angle_appear>70</angle_appear>
    <angle_disappear>80</angle_disappear>
    <near_clipping>0.05</near_clipping>
    <far_clipping>3.0</far_clipping>
    <fov_clipping>1</fov_clipping>
  </face>
</conf>
