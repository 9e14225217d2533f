oMh: {t: [0, 0, 0.07], thetau: [0, 0, 0]}
cMdBox: {t: [0, 0, 0.4], thetau: [0, 0, 0]}
head: {HeadYaw: 0, HeadPitch: 0}
taught: "x\\q"
