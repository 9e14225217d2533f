<?xml version="1.0"?>
<!-- vsgrasp model-based hand tracker configuration (ViSP vpMbGenericTracker,
     moving edges) for the hand model of models/hand.cao (the white wrist box,
     fingers and forearm of models/pepper.urdf), seen at 0.2 to 0.6 m by
     Pepper's bottom camera at 640x480. The range is the tracking one; from a
     joints' prediction the tracker searches wider (MbtHandParams). The camera
     comes from CAMERA_BOTTOM_INFO (or - -camera), not from this file. -->
<conf>
  <ecm>
    <mask>
      <size>5</size>
      <nb_mask>180</nb_mask>
    </mask>
    <range>
      <tracking>12</tracking>
    </range>
    <contrast>
      <edge_threshold>5000</edge_threshold>
      <mu1>0.5</mu1>
      <mu2>0.5</mu2>
    </contrast>
    <sample>
      <step>3</step>
    </sample>
  </ecm>
  <klt>
    <mask_border>3</mask_border>
    <max_features>200</max_features>
    <window_size>5</window_size>
    <quality>0.01</quality>
    <min_distance>4</min_distance>
    <harris>0.01</harris>
    <size_block>3</size_block>
    <pyramid_lvl>3</pyramid_lvl>
  </klt>
  <face>
    <angle_appear>75</angle_appear>
    <angle_disappear>82</angle_disappear>
    <near_clipping>0.05</near_clipping>
    <far_clipping>2.0</far_clipping>
    <fov_clipping>0</fov_clipping>
  </face>
</conf>
